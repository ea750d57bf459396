/**
 * @file
 * The C interface of armctl's real-time controller, for any language or tool with a C FFI.
 *
 * A controller is an opaque handle created from a scenario (a file or a YAML string: robot,
 * trajectory, controller gains, torque limits), then reset once and stepped once per sample:
 * @code
 *   armctl_controller* c = NULL;
 *   if (armctl_controller_create_from_file("paper.yaml", NULL, 0, &c) != ARMCTL_OK)
 *     fprintf(stderr, "%s\n", armctl_last_error());
 *   armctl_controller_reset(c, 0.0, q0);
 *   uint32_t status = armctl_controller_step(c, t, q, tau);   // every sample
 *   armctl_controller_destroy(c);
 * @endcode
 * Vectors are plain arrays of armctl_controller_dof() doubles (rad, N m). Functions returning an
 * ::armctl_error set a message for armctl_last_error() on failure. armctl_controller_step() and
 * armctl_controller_reset() never allocate, never block and never fail by error code: they
 * return status bits (ARMCTL_STATUS_*). A handle must not be used by two threads at once;
 * different handles are independent.
 */
#ifndef ARMCTL_C_API_H
#define ARMCTL_C_API_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/** Error codes of the functions that may fail (creation and queries). */
typedef enum armctl_error {
  ARMCTL_OK = 0,             /**< success */
  ARMCTL_ERROR_INPUT = 2,    /**< bad scenario: the message names the file and the key */
  ARMCTL_ERROR_ARGUMENT = 4, /**< a null pointer or a too small buffer */
  ARMCTL_ERROR_INTERNAL = 5  /**< any other failure (out of memory, a bug) */
} armctl_error;

/** Status bits of armctl_controller_reset() and armctl_controller_step(); 0 means ok. */
enum {
  ARMCTL_STATUS_SATURATED = 1u << 0,             /**< a joint's command exceeded its torque limit */
  ARMCTL_STATUS_HELD_NONFINITE_INPUT = 1u << 1,  /**< NaN/Inf input: previous torque held */
  ARMCTL_STATUS_HELD_NONFINITE_OUTPUT = 1u << 2, /**< the law gave NaN/Inf: previous torque held */
  ARMCTL_STATUS_HELD_TIME = 1u << 3,             /**< time did not increase: previous torque held */
  ARMCTL_STATUS_HELD_NOT_RESET = 1u << 4,        /**< step before a successful reset: zero torque */
  ARMCTL_STATUS_HELD_ARGUMENT = 1u << 5,         /**< a null pointer: previous torque held */
  ARMCTL_STATUS_HELD_INTERNAL = 1u << 6,         /**< an internal error: previous torque held */
  ARMCTL_STATUS_LATE_PERIOD = 1u << 7            /**< measured period above the late threshold */
};

/** An opaque real-time controller. */
typedef struct armctl_controller armctl_controller;

/**
 * Creates a controller from a scenario file, applying "key.path=value" overrides as
 * `armctl run --set` does.
 * @param path scenario file (YAML)
 * @param overrides array of `n_overrides` override strings (may be NULL when 0)
 * @param n_overrides number of overrides
 * @param out receives the handle; unchanged on failure
 * @return ARMCTL_OK, ARMCTL_ERROR_INPUT (see armctl_last_error()), ARMCTL_ERROR_ARGUMENT or
 *         ARMCTL_ERROR_INTERNAL
 */
armctl_error armctl_controller_create_from_file(const char* path, const char* const* overrides,
                                                size_t n_overrides, armctl_controller** out);

/**
 * Creates a controller from a scenario given as a YAML document in memory.
 * @param yaml the document (NUL-terminated)
 * @param label names the document in error messages (may be NULL)
 * @param out receives the handle; unchanged on failure
 * @return as armctl_controller_create_from_file()
 */
armctl_error armctl_controller_create_from_string(const char* yaml, const char* label,
                                                  armctl_controller** out);

/** Frees a controller; NULL is ignored. */
void armctl_controller_destroy(armctl_controller* c);

/** Number of joints n (the length of q and tau); 0 for NULL. */
int armctl_controller_dof(const armctl_controller* c);

/**
 * Whether every admissibility condition (16)-(19) of the gains holds, as `armctl check` reports.
 * @return 1 all hold, 0 one fails, -1 NULL handle
 */
int armctl_controller_admissible(const armctl_controller* c);

/**
 * Starts at time t0 (s) from the first measured positions q0 (n doubles, rad).
 * @return status bits; 0 on success
 */
uint32_t armctl_controller_reset(armctl_controller* c, double t0, const double* q0);

/**
 * One sample: measured positions q (n doubles, rad) at time t (s, increasing); writes the
 * applied torque to tau (n doubles, N m). Allocation-free and bounded in time.
 * @return status bits (ARMCTL_STATUS_*); 0 when nothing to report
 */
uint32_t armctl_controller_step(armctl_controller* c, double t, const double* q, double* tau);

/**
 * Copies the signals of the last accepted sample (e.g. theta_hat then vartheta) into out.
 * @param c the controller
 * @param out buffer of `capacity` doubles (may be NULL to query the size)
 * @param capacity its length
 * @return the number of signals, or -1 for a NULL handle; copies min(capacity, that) values
 */
int armctl_controller_signals(const armctl_controller* c, double* out, int capacity);

/** The message of the last failed call on this thread ("" if none); valid until the next call. */
const char* armctl_last_error(void);

/** The library version, e.g. "0.2.0". */
const char* armctl_version(void);

#ifdef __cplusplus
}
#endif

#endif /* ARMCTL_C_API_H */
