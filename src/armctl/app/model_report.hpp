#pragma once
/// @file
/// `armctl model`: what a user needs to know about a serial arm before designing a controller for
/// it: joints, masses, parameter counts and base combinations, physical validity, the sampled
/// sup |G_i(q)| beside each torque limit (the precondition of (16)), and optionally M, G and the
/// inverse-dynamics torque at one state.
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "armctl/model/serial_chain.hpp"
#include "armctl/model/urdf_loader.hpp"

namespace armctl::app {

/// What `armctl model` is asked.
struct ModelRequest {
  std::string file;                        ///< a URDF, or a scenario whose robot is of type urdf
  std::string base;                        ///< override the URDF's (or the scenario's) base link
  std::string tip;                         ///< override the URDF's (or the scenario's) tip link
  std::optional<Eigen::Vector3d> gravity;  ///< default: the scenario's, else [0, 0, -9.81]
  std::optional<Eigen::VectorXd> q;        ///< rad, a state for M, G and tau
  std::optional<Eigen::VectorXd> qdot;     ///< rad/s, with q
  std::optional<Eigen::VectorXd> qddot;    ///< rad/s^2, with q
};

/// The arm (its full and base parameter sets) and the report as JSON; InputError on bad input.
nlohmann::ordered_json model_report(const ModelRequest& request);
/// The same as text for the terminal.
std::string format_model_report(const nlohmann::ordered_json& report);

}  // namespace armctl::app
