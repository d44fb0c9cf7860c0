#pragma once
// The lamp's irradiance at the window's outer face, W/m^2, over a rectangle of
// physical size width x height centred on the origin (x, y in m). Either analytic
// (a uniform background plus rectangular hot zones) or a raster read from a CSV
// file. The map is normalised so that its integral equals the radiated power
// (electrical power x efficiency): only the shape comes from the keys or the file.
#include <filesystem>
#include <string>
#include <vector>

namespace sinter::thermal {

// A hot zone: a rectangle of width x height centred at (x, y), all in m, where the
// irradiance is peak_ratio times the background.
struct LampHotZone {
  double x = 0.0, y = 0.0, width = 0.0, height = 0.0;
};

class LampIrradianceMap {
public:
  // Uniform irradiance over width x height.
  static LampIrradianceMap uniform(double width, double height, double radiated_power);
  // Background plus hot zones (peak_ratio >= 1 relative to the background; zones may
  // extend past the map, the part outside is cut off; overlapping zones do not stack).
  static LampIrradianceMap analytic(double width, double height, std::vector<LampHotZone> zones,
                                    double peak_ratio, double radiated_power);
  // CSV raster of relative irradiance (non-negative numbers, comma or whitespace
  // separated, '#' starts a comment). Row 0 is the lowest y (y = -height/2 side),
  // column 0 the lowest x. Every row must have the same number of columns.
  static LampIrradianceMap from_csv(const std::filesystem::path& file, double width, double height,
                                    double radiated_power);

  double width() const { return width_; }
  double height() const { return height_; }
  double radiated_power() const { return power_; }   // W, the normalisation target
  // Integral of the map over its whole area, W (equals radiated_power() up to rounding).
  double integral() const;
  // Mean irradiance over the rectangle [x0, x1] x [y0, y1], W/m^2; zero outside the map.
  double mean_over(double x0, double x1, double y0, double y1) const;
  // Irradiance at a point, W/m^2.
  double at(double x, double y) const;
  // Highest irradiance anywhere on the map, W/m^2.
  double peak() const;
  std::string description() const { return description_; }

private:
  struct Rect { double x0, x1, y0, y1, value; };  // value added inside, W/m^2
  LampIrradianceMap() = default;
  void normalise();
  double raw_integral(double x0, double x1, double y0, double y1) const;

  double width_ = 0.0, height_ = 0.0, power_ = 0.0;
  std::vector<Rect> rects_;          // analytic: background + zones (already non-stacking)
  std::size_t raster_nx_ = 0, raster_ny_ = 0;
  std::vector<double> raster_;       // row-major, ny rows of nx values
  double scale_ = 1.0;               // normalisation factor applied to rects_ / raster_
  std::string description_;
};

}  // namespace sinter::thermal
