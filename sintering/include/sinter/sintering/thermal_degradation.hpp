#pragma once
// Thermal degradation of the polymer as an Arrhenius mass-loss law: the degraded mass fraction w (0..1) of a
// cell's solid grows by
//     dw/dt = A exp(-E / (R T)) (1 - w)^n,
// the single-step, n-th order model of TGA kinetics. The law is separable, so over any temperature history the
// new w depends on that history only through K = integral A exp(-E/(R T(t))) dt:
//     n = 1:  1 - w1 = (1 - w0) exp(-K)
//     n != 1: (1 - w1)^(1-n) = (1 - w0)^(1-n) - (1 - n) K   (n < 1: w reaches 1 in finite time)
// K is integrated per history interval with T linear in time, in the variable ln k (Gauss-Legendre on parts
// over which k changes by at most a factor e, from the hot end down to where k is e^-40 of its peak), and
// intervals too cold to matter (rate * dt < 1e-15) are skipped.
namespace sinter::sintering {

struct DegradationParameters {
  double pre_exponential = 0.0;    // A, 1/s (0: no degradation)
  double activation_energy = 0.0;  // E, J/mol
  double order = 1.0;              // n, reaction order
};

class ThermalDegradation {
public:
  static constexpr double kGasConstant = 8.314462618;  // J/(mol K)
  explicit ThermalDegradation(const DegradationParameters& p);
  const DegradationParameters& parameters() const { return p_; }
  bool active() const { return p_.pre_exponential > 0.0; }
  // k(T) = A exp(-E/(R T)), 1/s.
  double rate_constant(double T) const;
  // k(T1) from k0 = k(T0): k0 exp((E/R)(T1 - T0)/(T0 T1)), by its series without an exp when the exponent is
  // below 1e-3 (error below 1e-17 relative: a history's consecutive samples), else rate_constant(T1).
  double rate_constant_after(double k0, double T0, double T1) const;
  // integral of k(T(t)) dt over a step of length dt with T going linearly from T0 to T1 (0 when the step is
  // too cold for it to matter: k(max(T0, T1)) dt < 1e-15).
  double integral(double T0, double T1, double dt) const;
  // True when a history that never exceeds Tmax over a total time `duration` cannot count: every step of it
  // would be skipped by integral(). Lets a caller skip a cold column without an exp per sample.
  bool negligible(double Tmax, double duration) const;
  // integral() when k(T0) and k(T1) are already known (consecutive steps of a history share a sample). A step
  // over which T changes by little takes the log-mean of the two rates, corrected for the curvature of ln k
  // (within 1e-12 relative), without an exp; any other step is integral().
  double integral(double T0, double T1, double dt, double k0, double k1) const;
  // The degraded fraction after an exposure of integral K, from w0 (exact solution of the law).
  double degraded(double w0, double K) const;

private:
  DegradationParameters p_;
  double E_over_R_ = 0.0;
  double T_cold_ = 0.0;  // K: below it k < 1e-30 1/s, so any step of the history is skipped without an exp
};

}  // namespace sinter::sintering
