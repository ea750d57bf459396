// The C interface over rt::Controller: exceptions stop here and become error codes.
#include "armctl/c_api.h"
#include "armctl/io/yaml_reader.hpp"

#include <new>
#include <string>
#include <vector>

#include "armctl/error.hpp"
#include "armctl/io/scenario.hpp"
#include "armctl/rt/controller.hpp"
#include "armctl/version.hpp"

struct armctl_controller {
  armctl::rt::Controller rt;
};

namespace {

thread_local std::string g_last_error;

armctl_error fail(armctl_error code, const std::string& message) {
  g_last_error = message;
  return code;
}

// Runs `make` (which builds a scenario) and hands out a new controller, mapping exceptions.
template <typename Make>
armctl_error create(Make make, armctl_controller** out) {
  if (out == nullptr) return fail(ARMCTL_ERROR_ARGUMENT, "out is NULL");
  try {
    const armctl::io::Scenario sc = make();
    *out = new armctl_controller{armctl::rt::Controller::from_scenario(sc)};
    g_last_error.clear();
    return ARMCTL_OK;
  } catch (const armctl::InputError& e) {
    return fail(ARMCTL_ERROR_INPUT, e.what());
  } catch (const std::bad_alloc&) {
    return fail(ARMCTL_ERROR_INTERNAL, "out of memory");
  } catch (const std::exception& e) {
    return fail(ARMCTL_ERROR_INTERNAL, e.what());
  }
}

}  // namespace

extern "C" {

armctl_error armctl_controller_create_from_file(const char* path, const char* const* overrides,
                                                size_t n_overrides, armctl_controller** out) {
  if (path == nullptr) return fail(ARMCTL_ERROR_ARGUMENT, "path is NULL");
  if (n_overrides > 0 && overrides == nullptr)
    return fail(ARMCTL_ERROR_ARGUMENT, "overrides is NULL");
  return create(
      [&] {
        std::vector<std::string> set;
        for (size_t i = 0; i < n_overrides; ++i) {
          if (overrides[i] == nullptr)
            throw armctl::InputError("", "override " + std::to_string(i) + " is NULL");
          set.emplace_back(overrides[i]);
        }
        return armctl::io::load_scenario(path, set);
      },
      out);
}

armctl_error armctl_controller_create_from_string(const char* yaml, const char* label,
                                                  armctl_controller** out) {
  if (yaml == nullptr) return fail(ARMCTL_ERROR_ARGUMENT, "yaml is NULL");
  return create(
      [&] {
        const std::string name = label ? label : "<string>";
        return armctl::io::build_scenario(armctl::io::parse_yaml_text(yaml, name), name);
      },
      out);
}

void armctl_controller_destroy(armctl_controller* c) { delete c; }

int armctl_controller_dof(const armctl_controller* c) { return c ? c->rt.dof() : 0; }

int armctl_controller_admissible(const armctl_controller* c) {
  if (c == nullptr) return -1;
  const auto& report = c->rt.admissibility();
  return report && report->all_pass() ? 1 : 0;
}

uint32_t armctl_controller_reset(armctl_controller* c, double t0, const double* q0) {
  if (c == nullptr || q0 == nullptr) return ARMCTL_STATUS_HELD_ARGUMENT;
  armctl::Vec q(c->rt.dof());
  for (int i = 0; i < c->rt.dof(); ++i) q(i) = q0[i];
  return c->rt.reset(t0, q).flags;
}

uint32_t armctl_controller_step(armctl_controller* c, double t, const double* q, double* tau) {
  if (c == nullptr) return ARMCTL_STATUS_HELD_ARGUMENT;
  return c->rt.step(t, q, tau).flags;
}

int armctl_controller_signals(const armctl_controller* c, double* out, int capacity) {
  if (c == nullptr) return -1;
  const auto& s = c->rt.signals();
  const int n = static_cast<int>(s.size());
  for (int i = 0; out != nullptr && i < n && i < capacity; ++i) out[i] = s(i);
  return n;
}

const char* armctl_last_error(void) { return g_last_error.c_str(); }

const char* armctl_version(void) { return armctl::kVersion; }

}  // extern "C"

// The C status bits are the rt flags, one for one.
static_assert(static_cast<std::uint32_t>(ARMCTL_STATUS_SATURATED) ==
              static_cast<std::uint32_t>(armctl::rt::kSaturated));
static_assert(static_cast<std::uint32_t>(ARMCTL_STATUS_HELD_NONFINITE_INPUT) ==
              static_cast<std::uint32_t>(armctl::rt::kHeldNonFiniteInput));
static_assert(static_cast<std::uint32_t>(ARMCTL_STATUS_HELD_NONFINITE_OUTPUT) ==
              static_cast<std::uint32_t>(armctl::rt::kHeldNonFiniteOutput));
static_assert(static_cast<std::uint32_t>(ARMCTL_STATUS_HELD_TIME) ==
              static_cast<std::uint32_t>(armctl::rt::kHeldTimeNotIncreasing));
static_assert(static_cast<std::uint32_t>(ARMCTL_STATUS_HELD_NOT_RESET) ==
              static_cast<std::uint32_t>(armctl::rt::kHeldNotReset));
static_assert(static_cast<std::uint32_t>(ARMCTL_STATUS_HELD_ARGUMENT) ==
              static_cast<std::uint32_t>(armctl::rt::kHeldBadArgument));
static_assert(static_cast<std::uint32_t>(ARMCTL_STATUS_HELD_INTERNAL) ==
              static_cast<std::uint32_t>(armctl::rt::kHeldInternalError));
static_assert(static_cast<std::uint32_t>(ARMCTL_STATUS_LATE_PERIOD) ==
              static_cast<std::uint32_t>(armctl::rt::kLatePeriod));
