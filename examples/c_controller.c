/* The real-time controller through the C interface: a 1 kHz loop (simulated time) against a
 * crude plant (a double integrator with inertia 10 kg m^2 per joint), to show the calls and the status bits.
 *   c_controller [SCENARIO.yaml]                                                              */
#include <math.h>
#include <stdio.h>

#include <armctl/c_api.h>

int main(int argc, char** argv) {
  const char* path = argc > 1 ? argv[1] : ARMCTL_EXAMPLE_SCENARIOS "/paper-tuned.yaml";
  armctl_controller* c = NULL;
  if (armctl_controller_create_from_file(path, NULL, 0, &c) != ARMCTL_OK) {
    fprintf(stderr, "error: %s\n", armctl_last_error());
    return 2;
  }
  const int n = armctl_controller_dof(c);
  if (n > 7) return 1;
  double q[7] = {0}, qdot[7] = {0}, tau[7] = {0}, sig[256];
  q[0] = -1.5707963267948966; /* rad */
  q[1] = -1.5707963267948966;
  printf("armctl %s (C API): %d joints, gains admissible: %s\n", armctl_version(), n,
         armctl_controller_admissible(c) == 1 ? "yes" : "no");
  unsigned saturated = 0, held = 0;
  if (armctl_controller_reset(c, 0.0, q) != 0) return 1;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * 1e-3;
    const uint32_t s = armctl_controller_step(c, t, q, tau);
    saturated += (s & ARMCTL_STATUS_SATURATED) != 0;
    held += (s & (ARMCTL_STATUS_HELD_NONFINITE_INPUT | ARMCTL_STATUS_HELD_NONFINITE_OUTPUT |
                  ARMCTL_STATUS_HELD_TIME | ARMCTL_STATUS_HELD_NOT_RESET)) != 0;
    for (int i = 0; i < n; ++i) { /* semi-implicit Euler of q'' = tau / 10 */
      qdot[i] += 1e-3 * tau[i] / 10.0;
      q[i] += 1e-3 * qdot[i];
    }
  }
  /* A NaN measurement: the previous torque is held and flagged. */
  q[0] = NAN;
  const uint32_t s = armctl_controller_step(c, 1.001, q, tau);
  printf("NaN sample: status 0x%x (held non-finite input: %s)\n", (unsigned)s,
         (s & ARMCTL_STATUS_HELD_NONFINITE_INPUT) ? "yes" : "no");
  const int m = armctl_controller_signals(c, sig, 256);
  printf("1001 samples: %u saturated, %u held; %d signals, first %.4g; tau = (%.4g, %.4g) N m\n",
         saturated, held, m, m > 0 ? sig[0] : 0.0, tau[0], tau[1]);
  armctl_controller_destroy(c);
  return held == 0 && (s & ARMCTL_STATUS_HELD_NONFINITE_INPUT) ? 0 : 1;
}
