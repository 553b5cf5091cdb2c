#include "sim/vehicle_file.hpp"

#include <cmath>

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/fields.hpp"

namespace marl::sim {
namespace {

void add_energy(Fields<VehicleModel>& f) {
  f.add("energy_capacity", &VehicleModel::energy_capacity, "J, battery or fuel when full")
      .greater_than(0);
  f.add("refuel_power", &VehicleModel::refuel_power, "J/s regained while within the base radius")
      .at_least(0);
}

const Fields<VehicleModel>& multirotor_fields() {
  static const Fields<VehicleModel> fields = [] {
    Fields<VehicleModel> f(default_vehicle(VehicleType::MultiRotor));
    f.add("mass", nested(&VehicleModel::multirotor, &MultiRotorParams::mass), "kg").greater_than(0);
    f.add("arm", nested(&VehicleModel::multirotor, &MultiRotorParams::arm), "m, centre to rotor")
        .greater_than(0);
    f.add("k_thrust", nested(&VehicleModel::multirotor, &MultiRotorParams::k_thrust),
          "N/(rad/s)^2, rotor thrust k_f w^2")
        .greater_than(0);
    f.add("k_torque", nested(&VehicleModel::multirotor, &MultiRotorParams::k_torque),
          "N m/(rad/s)^2, rotor drag torque k_m w^2")
        .greater_than(0);
    f.add("max_rotor_speed", nested(&VehicleModel::multirotor, &MultiRotorParams::max_rotor_speed),
          "rad/s")
        .greater_than(0);
    f.add("motor_time_constant",
          nested(&VehicleModel::multirotor, &MultiRotorParams::motor_time_constant),
          "s, first-order motor lag")
        .greater_than(0);
    f.add("linear_drag", nested(&VehicleModel::multirotor, &MultiRotorParams::linear_drag),
          "N/(m/s)")
        .at_least(0);
    f.add("max_speed", nested(&VehicleModel::multirotor, &MultiRotorParams::max_speed),
          "m/s, controller's speed limit")
        .greater_than(0);
    f.add("max_tilt", nested(&VehicleModel::multirotor, &MultiRotorParams::max_tilt),
          "rad, controller's tilt limit")
        .in_range(0.05, 1.2);
    add_energy(f);
    f.check([](const VehicleModel& v, const Params& p) {
      const MultiRotorParams& m = v.multirotor;
      const double max_thrust = 4 * m.k_thrust * m.max_rotor_speed * m.max_rotor_speed;
      if (max_thrust < 1.2 * m.mass * 9.81) {
        p.fail("max_rotor_speed", "the rotors cannot lift 1.2 times the weight (" +
                                      std::to_string(max_thrust) + " N)");
      }
    });
    return f;
  }();
  return fields;
}

const Fields<VehicleModel>& helicopter_fields() {
  static const Fields<VehicleModel> fields = [] {
    Fields<VehicleModel> f(default_vehicle(VehicleType::Helicopter));
    f.add("mass", nested(&VehicleModel::helicopter, &HelicopterParams::mass), "kg").greater_than(0);
    f.add("max_thrust", nested(&VehicleModel::helicopter, &HelicopterParams::max_thrust),
          "N, main rotor")
        .greater_than(0);
    f.add("hub_height", nested(&VehicleModel::helicopter, &HelicopterParams::hub_height),
          "m, rotor hub above the centre of mass")
        .at_least(0);
    f.add("hub_stiffness", nested(&VehicleModel::helicopter, &HelicopterParams::hub_stiffness),
          "N m/rad of tip-path-plane tilt")
        .at_least(0);
    f.add("flapping_time_constant",
          nested(&VehicleModel::helicopter, &HelicopterParams::flapping_time_constant), "s")
        .greater_than(0);
    f.add("linear_drag", nested(&VehicleModel::helicopter, &HelicopterParams::linear_drag),
          "N/(m/s)")
        .at_least(0);
    f.add("max_speed", nested(&VehicleModel::helicopter, &HelicopterParams::max_speed), "m/s")
        .greater_than(0);
    add_energy(f);
    f.check([](const VehicleModel& v, const Params& p) {
      const HelicopterParams& h = v.helicopter;
      if (h.max_thrust < 1.2 * h.mass * 9.81) {
        p.fail("max_thrust", "the main rotor cannot lift 1.2 times the weight");
      }
    });
    return f;
  }();
  return fields;
}

const Fields<VehicleModel>& fixed_wing_fields() {
  static const Fields<VehicleModel> fields = [] {
    Fields<VehicleModel> f(default_vehicle(VehicleType::FixedWing));
    f.add("mass", nested(&VehicleModel::fixed_wing, &FixedWingParams::mass), "kg").greater_than(0);
    f.add("wing_area", nested(&VehicleModel::fixed_wing, &FixedWingParams::wing_area), "m^2")
        .greater_than(0);
    f.add("max_thrust", nested(&VehicleModel::fixed_wing, &FixedWingParams::max_thrust),
          "N at full throttle")
        .greater_than(0);
    f.add("cruise_speed", nested(&VehicleModel::fixed_wing, &FixedWingParams::cruise_speed), "m/s")
        .greater_than(0);
    f.add("min_speed", nested(&VehicleModel::fixed_wing, &FixedWingParams::min_speed),
          "m/s, must be above the stall speed")
        .greater_than(0);
    f.add("max_bank", nested(&VehicleModel::fixed_wing, &FixedWingParams::max_bank), "rad")
        .in_range(0.05, 1.2);
    f.add("loiter_radius", nested(&VehicleModel::fixed_wing, &FixedWingParams::loiter_radius),
          "m, must be a turn the bank limit allows")
        .greater_than(0);
    add_energy(f);
    f.check([](const VehicleModel& v, const Params& p) {
      const FixedWingParams& w = v.fixed_wing;
      if (w.min_speed <= w.stall_speed()) {
        p.fail("min_speed",
               "must be above the stall speed of " + std::to_string(w.stall_speed()) + " m/s");
      }
      if (w.cruise_speed < w.min_speed) p.fail("cruise_speed", "must be at least min_speed");
      const double turn = w.cruise_speed * w.cruise_speed / (9.81 * std::tan(w.max_bank));
      if (w.loiter_radius < turn) {
        p.fail("loiter_radius", "tighter than the " + std::to_string(turn) +
                                    " m turn the bank limit allows at cruise speed");
      }
    });
    return f;
  }();
  return fields;
}

}  // namespace

std::array<VehicleModel, 3> load_vehicle_file(const std::filesystem::path& path) {
  const ConfigDocument doc = ConfigDocument::from_file(path);
  std::array<VehicleModel, 3> v = {default_vehicle(VehicleType::MultiRotor),
                                   default_vehicle(VehicleType::Helicopter),
                                   default_vehicle(VehicleType::FixedWing)};
  const YAML::Node none;
  const auto section = [&](const std::string& name) -> YAML::Node {
    for (const auto& [key, node] : doc.mapping_entries(doc.root(), "")) {
      if (key == name) return node;
    }
    return none;
  };
  for (const auto& [key, node] : doc.mapping_entries(doc.root(), "")) {
    if (key != "multirotor" && key != "helicopter" && key != "fixed_wing") {
      throw InputError(doc.location(node, key), key,
                       "unknown vehicle type; the sections are multirotor, helicopter and "
                       "fixed_wing");
    }
  }
  v[0] = multirotor_fields().read(
      doc.validate_section(section("multirotor"), "multirotor", multirotor_fields().schema()));
  v[1] = helicopter_fields().read(
      doc.validate_section(section("helicopter"), "helicopter", helicopter_fields().schema()));
  v[2] = fixed_wing_fields().read(
      doc.validate_section(section("fixed_wing"), "fixed_wing", fixed_wing_fields().schema()));
  return v;
}

}  // namespace marl::sim
