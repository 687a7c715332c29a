// Saving and loading a semantic object map: DIR/map.json (objects, labels, envelopes, warnings)
// with one binary PCD file per object cloud in DIR/clouds/. Every file is written atomically and
// map.json last, so a map folder with a map.json is always complete.
#pragma once

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>

#include "perception/object_map.h"

namespace semsafe::perception {

struct MapIoError : std::runtime_error { using std::runtime_error::runtime_error; };

// Writes the map; `extra` (an object) is stored under "source" in map.json, e.g. the dataset path.
void save_map(const MapResult& map, const std::string& dir, const nlohmann::json& extra = nlohmann::json::object());
// Reads a map written by save_map; throws MapIoError naming the file and the field.
MapResult load_map(const std::string& dir);

// Binary PCD v0.7 (x y z float) through core::write_file_atomic; read back with PCL.
void write_pcd(const std::string& path, const Cloud& cloud);
Cloud read_pcd(const std::string& path);

nlohmann::json superquadric_to_json(const geometry::Superquadric& sq);
geometry::Superquadric superquadric_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace semsafe::perception
