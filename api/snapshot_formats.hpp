#pragma once
// A snapshot document (GET /jobs/{id}/results/snapshots/{k}: {count, fields: {NAME:
// {components, unit, values}}, time, ...}) in the formats DualSPHysics and PySPH users reach
// for (issue 11 §2):
//   CSV  one row per particle: x, y, z, then each field (a vector as NAME_x, NAME_y, NAME_z),
//        a header line, RFC 4180;
//   VTU  VTK's XML UnstructuredGrid, one vertex cell per particle, every field as point data
//        (ParaView, VisIt, pyvista read it as it is).
// Throws std::invalid_argument for a document without a position field.
#include <string>

#include <nlohmann/json.hpp>

namespace liqsph::api {

std::string snapshot_csv(const nlohmann::json& snapshot);
std::string snapshot_vtu(const nlohmann::json& snapshot);

}  // namespace liqsph::api
