#pragma once
// Wear measured on the rig (docs/measured-data.md, "Wear measurements"):
// either maximum depths by crank-angle region, or a profilometer height map
// (x, y, z columns, or a grid whose header holds the x positions) from which
// the worn depth below the unworn reference plane is found.
#include <string>
#include <utility>
#include <vector>

#include "core/io/read_options.h"

namespace jw::io {

struct WearRegion {
  double from_deg = 0.0, to_deg = 0.0;
  double max_depth_m = 0.0;
};

struct HeightMap {
  std::vector<double> x_m, y_m, z_m;  // one entry per measured point
};

struct WearMeasurement {
  std::string file;
  enum class Kind { Regions, HeightMap } kind = Kind::Regions;
  std::vector<std::pair<std::string, std::string>> metadata;
  std::vector<WearRegion> regions;  // Kind::Regions
  HeightMap height_map;             // Kind::HeightMap
  double max_depth_m = 0.0;         // largest region depth, or deepest point below the reference plane
  std::string meta(const std::string& key) const;
};

// True if the header line names a wear layout (region_deg_from..., x/y/z, or a grid).
bool isWearHeader(const std::vector<std::string>& header);

WearMeasurement readWearMeasurement(const std::string& path, const ReadOptions& options = {});
WearMeasurement parseWearMeasurement(std::string_view text, const std::string& file, const ReadOptions& options = {});

// Depth of the deepest point below the reference plane z = a + b x + c y,
// fitted by least squares to the unworn points (points more than 3 robust
// standard deviations below the plane are dropped and the plane refitted).
double wornDepthBelowReference(const HeightMap& map);

}  // namespace jw::io
