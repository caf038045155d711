#pragma once
// One factory per treatment file, for core/boundary/registry.cpp (internal to core/boundary).
#include <memory>

#include "core/boundary/wall_treatment.hpp"

namespace liqsph {

template <int D> std::unique_ptr<WallTreatment<D>> make_adami();              // adami.cpp
template <int D> std::unique_ptr<WallTreatment<D>> make_generalized_adami();  // generalized_adami.cpp
template <int D> std::unique_ptr<WallTreatment<D>> make_mdbc();               // mdbc.cpp

}  // namespace liqsph
