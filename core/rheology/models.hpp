#pragma once
// Factories of the shipped models, one per file; registry.cpp lists them by name.
#include <memory>

#include "core/rheology/rheology.hpp"

namespace liqsph::rheology {

std::unique_ptr<RheologyModel> make_newtonian(const MaterialSpec& material);
std::unique_ptr<RheologyModel> make_bingham(const MaterialSpec& material);
std::unique_ptr<RheologyModel> make_pseudo_plastic(const MaterialSpec& material);

}  // namespace liqsph::rheology
