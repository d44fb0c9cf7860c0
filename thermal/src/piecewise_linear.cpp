// Tabulated property y(x): linear between points, constant beyond the ends,
// with an exact integral (cumulative trapezoid areas + a partial segment).
#include "sinter/thermal/piecewise_linear.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <utility>

namespace sinter::thermal {

PiecewiseLinear::PiecewiseLinear(double constant)
    : PiecewiseLinear(std::vector<std::pair<double, double>>{{0.0, constant}}) {}

PiecewiseLinear::PiecewiseLinear(std::vector<std::pair<double, double>> points) {
  if (points.empty()) {
    throw std::invalid_argument("PiecewiseLinear: at least one point is required");
  }
  x_.reserve(points.size());
  y_.reserve(points.size());
  cumulative_.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto [x, y] = points[i];
    if (!std::isfinite(x) || !std::isfinite(y)) {
      throw std::invalid_argument("PiecewiseLinear: point " + std::to_string(i) +
                                  " is not finite");
    }
    if (i > 0 && !(x > x_.back())) {
      throw std::invalid_argument("PiecewiseLinear: x must be strictly increasing (point " +
                                  std::to_string(i) + ")");
    }
    cumulative_.push_back(i == 0 ? 0.0
                                 : cumulative_.back() + 0.5 * (y + y_.back()) * (x - x_.back()));
    x_.push_back(x);
    y_.push_back(y);
  }
}

double PiecewiseLinear::operator()(double x) const {
  if (x_.empty()) throw std::logic_error("PiecewiseLinear: evaluated an empty table");
  if (std::isnan(x)) return x;
  if (x <= x_.front()) return y_.front();
  if (x >= x_.back()) return y_.back();
  const auto it = std::upper_bound(x_.begin(), x_.end(), x);
  const auto i = static_cast<std::size_t>(it - x_.begin()) - 1;
  const double s = (x - x_[i]) / (x_[i + 1] - x_[i]);
  return y_[i] + s * (y_[i + 1] - y_[i]);
}

double PiecewiseLinear::primitive(double x) const {
  if (std::isnan(x)) return x;
  if (x <= x_.front()) return y_.front() * (x - x_.front());
  if (x >= x_.back()) return cumulative_.back() + y_.back() * (x - x_.back());
  const auto it = std::upper_bound(x_.begin(), x_.end(), x);
  const auto i = static_cast<std::size_t>(it - x_.begin()) - 1;
  const double dx = x - x_[i];
  const double slope = (y_[i + 1] - y_[i]) / (x_[i + 1] - x_[i]);
  return cumulative_[i] + dx * (y_[i] + 0.5 * slope * dx);
}

double PiecewiseLinear::integral(double a, double b) const {
  if (x_.empty()) throw std::logic_error("PiecewiseLinear: integrated an empty table");
  return primitive(b) - primitive(a);
}

}  // namespace sinter::thermal
