#include "sim/vehicle_file.hpp"

#include "core/config.hpp"
#include "core/error.hpp"
#include "core/schema.hpp"

namespace marl::sim {
namespace {

void energy_params(Schema& s, const VehicleModel& v) {
  s.real("energy_capacity", v.energy_capacity, "J, battery or fuel when full").greater_than(0);
  s.real("refuel_power", v.refuel_power, "J/s regained while within the base radius").at_least(0);
}

void read_energy(const Params& p, VehicleModel& v) {
  v.energy_capacity = p.real("energy_capacity");
  v.refuel_power = p.real("refuel_power");
}

const Schema& multirotor_schema() {
  static const Schema schema = [] {
    const VehicleModel d = default_vehicle(VehicleType::MultiRotor);
    const MultiRotorParams& p = d.multirotor;
    Schema s;
    s.real("mass", p.mass, "kg").greater_than(0);
    s.real("arm", p.arm, "m, centre to rotor").greater_than(0);
    s.real("k_thrust", p.k_thrust, "N/(rad/s)^2, rotor thrust k_f w^2").greater_than(0);
    s.real("k_torque", p.k_torque, "N m/(rad/s)^2, rotor drag torque k_m w^2").greater_than(0);
    s.real("max_rotor_speed", p.max_rotor_speed, "rad/s").greater_than(0);
    s.real("motor_time_constant", p.motor_time_constant, "s, first-order motor lag")
        .greater_than(0);
    s.real("linear_drag", p.linear_drag, "N/(m/s)").at_least(0);
    s.real("max_speed", p.max_speed, "m/s, controller's speed limit").greater_than(0);
    s.real("max_tilt", p.max_tilt, "rad, controller's tilt limit").in_range(0.05, 1.2);
    energy_params(s, d);
    return s;
  }();
  return schema;
}

const Schema& helicopter_schema() {
  static const Schema schema = [] {
    const VehicleModel d = default_vehicle(VehicleType::Helicopter);
    const HelicopterParams& p = d.helicopter;
    Schema s;
    s.real("mass", p.mass, "kg").greater_than(0);
    s.real("max_thrust", p.max_thrust, "N, main rotor").greater_than(0);
    s.real("hub_height", p.hub_height, "m, rotor hub above the centre of mass").at_least(0);
    s.real("hub_stiffness", p.hub_stiffness, "N m/rad of tip-path-plane tilt").at_least(0);
    s.real("flapping_time_constant", p.flapping_time_constant, "s").greater_than(0);
    s.real("linear_drag", p.linear_drag, "N/(m/s)").at_least(0);
    s.real("max_speed", p.max_speed, "m/s").greater_than(0);
    energy_params(s, d);
    return s;
  }();
  return schema;
}

const Schema& fixed_wing_schema() {
  static const Schema schema = [] {
    const VehicleModel d = default_vehicle(VehicleType::FixedWing);
    const FixedWingParams& p = d.fixed_wing;
    Schema s;
    s.real("mass", p.mass, "kg").greater_than(0);
    s.real("wing_area", p.wing_area, "m^2").greater_than(0);
    s.real("max_thrust", p.max_thrust, "N at full throttle").greater_than(0);
    s.real("cruise_speed", p.cruise_speed, "m/s").greater_than(0);
    s.real("min_speed", p.min_speed, "m/s, must be above the stall speed").greater_than(0);
    s.real("max_bank", p.max_bank, "rad").in_range(0.05, 1.2);
    s.real("loiter_radius", p.loiter_radius, "m, must be a turn the bank limit allows")
        .greater_than(0);
    energy_params(s, d);
    return s;
  }();
  return schema;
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
  {
    const Params p = doc.validate_section(section("multirotor"), "multirotor", multirotor_schema());
    MultiRotorParams& m = v[0].multirotor;
    m.mass = p.real("mass");
    m.arm = p.real("arm");
    m.k_thrust = p.real("k_thrust");
    m.k_torque = p.real("k_torque");
    m.max_rotor_speed = p.real("max_rotor_speed");
    m.motor_time_constant = p.real("motor_time_constant");
    m.linear_drag = p.real("linear_drag");
    m.max_speed = p.real("max_speed");
    m.max_tilt = p.real("max_tilt");
    read_energy(p, v[0]);
    const double max_thrust = 4 * m.k_thrust * m.max_rotor_speed * m.max_rotor_speed;
    if (max_thrust < 1.2 * m.mass * 9.81) {
      p.fail("max_rotor_speed",
             "the rotors cannot lift 1.2 times the weight (" + std::to_string(max_thrust) + " N)");
    }
  }
  {
    const Params p = doc.validate_section(section("helicopter"), "helicopter", helicopter_schema());
    HelicopterParams& h = v[1].helicopter;
    h.mass = p.real("mass");
    h.max_thrust = p.real("max_thrust");
    h.hub_height = p.real("hub_height");
    h.hub_stiffness = p.real("hub_stiffness");
    h.flapping_time_constant = p.real("flapping_time_constant");
    h.linear_drag = p.real("linear_drag");
    h.max_speed = p.real("max_speed");
    read_energy(p, v[1]);
    if (h.max_thrust < 1.2 * h.mass * 9.81) {
      p.fail("max_thrust", "the main rotor cannot lift 1.2 times the weight");
    }
  }
  {
    const Params p = doc.validate_section(section("fixed_wing"), "fixed_wing", fixed_wing_schema());
    FixedWingParams& f = v[2].fixed_wing;
    f.mass = p.real("mass");
    f.wing_area = p.real("wing_area");
    f.max_thrust = p.real("max_thrust");
    f.cruise_speed = p.real("cruise_speed");
    f.min_speed = p.real("min_speed");
    f.max_bank = p.real("max_bank");
    f.loiter_radius = p.real("loiter_radius");
    read_energy(p, v[2]);
    if (f.min_speed <= f.stall_speed()) {
      p.fail("min_speed",
             "must be above the stall speed of " + std::to_string(f.stall_speed()) + " m/s");
    }
    if (f.cruise_speed < f.min_speed) p.fail("cruise_speed", "must be at least min_speed");
    const double turn = f.cruise_speed * f.cruise_speed / (9.81 * std::tan(f.max_bank));
    if (f.loiter_radius < turn) {
      p.fail("loiter_radius", "tighter than the " + std::to_string(turn) +
                                  " m turn the bank limit allows at cruise speed");
    }
  }
  return v;
}

}  // namespace marl::sim
