#pragma once
// A tabulated property y(x), linear between points and constant beyond the ends.
// Its integral is exact, which is what lets the heat solver close its energy
// balance to solver tolerance (stored heat = integral of rho*c_p dT).
#include <utility>
#include <vector>

namespace sinter::thermal {

class PiecewiseLinear {
public:
  PiecewiseLinear() = default;
  explicit PiecewiseLinear(double constant);
  // Points must have strictly increasing x; throws std::invalid_argument otherwise.
  explicit PiecewiseLinear(std::vector<std::pair<double, double>> points);

  double operator()(double x) const;
  // Exact integral of y from a to b (b < a gives the negative).
  double integral(double a, double b) const;
  bool empty() const { return x_.empty(); }

private:
  double primitive(double x) const;  // integral from x_.front() to x
  std::vector<double> x_, y_, cumulative_;
};

}  // namespace sinter::thermal
