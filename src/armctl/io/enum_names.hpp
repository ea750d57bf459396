#pragma once
/// @file
/// The words of the scenario file for the enums of the core (one table each, read and written).
#include "armctl/io/scenario.hpp"
#include "armctl/names.hpp"
#include "armctl/simulation/simulator.hpp"

namespace armctl::io {

/// simulation.mode: continuous or sampled.
inline constexpr EnumTable<simulation::Mode, 2> kModeNames{
    {{simulation::Mode::continuous, "continuous"}, {simulation::Mode::sampled, "sampled"}}};
/// simulation.integrator: dopri5 or cvode_bdf.
inline constexpr EnumTable<simulation::Integrator, 2> kIntegratorNames{
    {{simulation::Integrator::dopri5, "dopri5"}, {simulation::Integrator::cvode_bdf, "cvode_bdf"}}};
/// output.log_format: csv, npy or both.
inline constexpr EnumTable<LogFormat, 3> kLogFormatNames{
    {{LogFormat::csv, "csv"}, {LogFormat::npy, "npy"}, {LogFormat::both, "both"}}};

///@{
/// The scenario word of an enum value.
inline const char* to_string(simulation::Mode m) { return enum_name(kModeNames, m); }
inline const char* to_string(simulation::Integrator i) { return enum_name(kIntegratorNames, i); }
inline const char* to_string(LogFormat f) { return enum_name(kLogFormatNames, f); }
///@}

}  // namespace armctl::io
