#include "core/fields.hpp"

#include <gtest/gtest.h>

#include "core/experiment.hpp"
#include "core/registry.hpp"
#include "core/sections.hpp"
#include "nn/layer.hpp"
#include "sim/vehicle.hpp"
#include "test_support.hpp"

namespace marl {
namespace {

enum class Colour { Red, Green };

struct Example {
  double rate = 0.5;
  int count = 3;
  bool flag = true;
  std::string label = "x";
  Colour colour = Colour::Green;
  struct {
    long long steps = 7;
  } inner;
};

const Fields<Example>& example_fields() {
  static const Fields<Example> fields = [] {
    Fields<Example> f;
    f.add("rate", &Example::rate, "a rate").in_range(0, 1);
    f.add("count", &Example::count, "a count").at_least(1);
    f.add("flag", &Example::flag, "a flag");
    f.add("label", &Example::label, "a label");
    f.choice("colour", &Example::colour, {{"red", Colour::Red}, {"green", Colour::Green}},
             "a colour");
    f.add(
        "steps", [](Example & e) -> auto& { return e.inner.steps; }, "nested");
    f.check([](const Example& e, const Params& p) {
      if (e.count > 5 && !e.flag) p.fail("count", "above 5 needs the flag");
    });
    return f;
  }();
  return fields;
}

Params validate(const std::string& yaml, const Schema& schema) {
  const ConfigDocument doc = ConfigDocument::from_string("s: " + yaml, "t.yaml", ".");
  return doc.validate_section(doc.root()["s"], "s", schema);
}

TEST(Fields, DefaultsComeFromTheDefinitionStruct) {
  const Schema& schema = example_fields().schema();
  ASSERT_EQ(schema.params().size(), 6u);
  EXPECT_EQ(std::get<double>(*schema.find("rate")->default_value), 0.5);
  EXPECT_EQ(std::get<std::int64_t>(*schema.find("count")->default_value), 3);
  EXPECT_EQ(std::get<bool>(*schema.find("flag")->default_value), true);
  EXPECT_EQ(std::get<std::string>(*schema.find("colour")->default_value), "green");
  EXPECT_EQ(std::get<std::int64_t>(*schema.find("steps")->default_value), 7);
  EXPECT_EQ(schema.find("colour")->kind, ParamKind::Choice);
  EXPECT_EQ(schema.find("colour")->choices, (std::vector<std::string>{"red", "green"}));
}

TEST(Fields, ReadsWritesAndChecks) {
  const Example e = example_fields().read(
      validate("{rate: 0.25, colour: red, steps: 9}", example_fields().schema()));
  EXPECT_EQ(e.rate, 0.25);
  EXPECT_EQ(e.colour, Colour::Red);
  EXPECT_EQ(e.inner.steps, 9);
  EXPECT_EQ(e.count, 3);
  const FieldValues values = example_fields().write(e);
  ASSERT_EQ(values.size(), 6u);
  EXPECT_EQ(values[4].first, "colour");
  EXPECT_EQ(std::get<std::string>(values[4].second), "red");
  EXPECT_FALSE(example_fields().equal(e, Example{}));
  EXPECT_TRUE(example_fields().equal(e, e));
  try {
    example_fields().read(validate("{count: 6, flag: false}", example_fields().schema()));
    FAIL() << "the cross-key check did not run";
  } catch (const InputError& error) {
    EXPECT_EQ(error.key(), "s.count");
  }
}

// A name outside a choice table never reaches a value: validation names the key, and a value
// that slipped past validation is a logic error, never a silent default.
TEST(Fields, AnUnknownChoiceReachesNoDefault) {
  EXPECT_THROW(validate("{colour: blue}", example_fields().schema()), InputError);
  Params p = validate("{}", example_fields().schema());
  p.set("colour", std::string("blue"), {});
  EXPECT_THROW(example_fields().read(p), std::logic_error);
  Example e;
  e.colour = static_cast<Colour>(7);
  EXPECT_THROW(example_fields().write(e), std::logic_error);
  Fields<Example> twice;
  EXPECT_THROW(twice.choice("colour", &Example::colour,
                            {{"red", Colour::Red}, {"also_red", Colour::Red}}, "doc"),
               std::logic_error);
}

// Params for a schema with every key at its default; required keys get a plausible value.
Params defaults_of(const Schema& schema, const std::string& section) {
  Params p(section, {});
  for (const auto& spec : schema.params()) {
    if (spec.default_value) {
      p.set(spec.name, *spec.default_value, {});
    } else if (spec.kind == ParamKind::InputFile || spec.kind == ParamKind::String) {
      p.set(spec.name, (testing::source_dir() / "configs/maps/4x3.txt").string(), {});
    } else {
      p.set(spec.name, static_cast<std::int64_t>(spec.min ? *spec.min + 1 : 1), {});
    }
  }
  return p;
}

// Every key of every registered component: each choice name reads into a value that writes
// back as the same name, and a name outside the table is refused.
template <class RegistryT>
void check_registry(const RegistryT& registry, const std::string& section) {
  for (const auto& entry : registry.entries()) {
    SCOPED_TRACE(section + " " + entry.name);
    ASSERT_TRUE(entry.resolve) << "built without a key table";
    const Params defaults = defaults_of(entry.schema, section);
    const FieldValues written = entry.resolve(defaults);
    ASSERT_EQ(written.size(), entry.schema.params().size());
    for (std::size_t i = 0; i < written.size(); ++i) {
      EXPECT_EQ(written[i].first, entry.schema.params()[i].name);
      EXPECT_EQ(written[i].second, defaults.entries()[i].value) << written[i].first;
    }
    for (const auto& spec : entry.schema.params()) {
      if (spec.kind != ParamKind::Choice) continue;
      for (const auto& choice : spec.choices) {
        Params p = defaults;
        p.set(spec.name, choice, {});
        bool named = false;
        try {
          for (const auto& [name, value] : entry.resolve(p)) {
            if (name == spec.name) named = std::get<std::string>(value) == choice;
          }
        } catch (const InputError&) {
          named = true;  // a cross-key check refuses this choice with the defaults: fine
        }
        EXPECT_TRUE(named) << spec.name << ": " << choice;
      }
      Params p = defaults;
      p.set(spec.name, std::string("no_such_choice"), {});
      EXPECT_THROW(entry.resolve(p), std::logic_error) << spec.name;
    }
  }
}

TEST(Fields, EveryRegisteredComponentRoundTripsItsChoices) {
  check_registry(EnvironmentRegistry::global(), "environment");
  check_registry(AlgorithmRegistry::global(), "algorithm");
  check_registry(nn::LayerRegistry::global(), "layer");
  check_registry(sim::VehicleKindRegistry::global(), "vehicle");
  EXPECT_GE(EnvironmentRegistry::global().entries().size(), 5u);
  EXPECT_GE(AlgorithmRegistry::global().entries().size(), 5u);
}

TEST(Fields, EverySectionRoundTripsItsChoices) {
  for (const auto& def : SectionRegistry::global().entries()) {
    SCOPED_TRACE(def.name);
    ASSERT_NE(def.schema, nullptr);
    ASSERT_TRUE(def.same);
    for (const auto& spec : def.schema->params()) {
      if (spec.kind != ParamKind::Choice) continue;
      for (const auto& choice : spec.choices) {
        const ConfigDocument doc = ConfigDocument::from_string(
            def.name + ": {" + spec.name + ": " + choice + "}", "t.yaml", ".");
        std::any value;
        try {
          value = def.parse(doc, doc.root()[def.name], def.name);
        } catch (const InputError&) {
          continue;  // refused with the other keys at their defaults
        }
        YAML::Emitter out;
        out << YAML::BeginMap << YAML::Key << def.name << YAML::Value;
        def.emit(out, value);
        out << YAML::EndMap;
        const ConfigDocument again = ConfigDocument::from_string(out.c_str(), "r.yaml", ".");
        EXPECT_TRUE(def.same(value, def.parse(again, again.root()[def.name], def.name)))
            << spec.name << ": " << choice;
        EXPECT_NE(std::string(out.c_str()).find(spec.name + ": " + choice), std::string::npos)
            << out.c_str();
      }
    }
  }
}

// Every shipped config: the resolved config, read again, gives the same definitions of every
// component and section, and the same text.
TEST(Fields, ShippedConfigsRoundTripThroughTheResolvedConfig) {
  int configs = 0;
  for (const auto& file : std::filesystem::directory_iterator(testing::source_dir() / "configs")) {
    if (file.path().extension() != ".yaml" || file.path().stem() == "vehicles") continue;
    SCOPED_TRACE(file.path().string());
    ++configs;
    const ExperimentSpec spec =
        resolve_experiment(ConfigDocument::from_file(file.path()), file.path().stem().string());
    for (const auto& [name, entry] : spec.sections.entries()) entry.used = true;
    const std::string text = spec.resolved_yaml();
    // Read back from a run folder, which holds the copies of the input files it names.
    const testing::TempDir run;
    copy_input_files(spec, run.path());
    ExperimentSpec again =
        resolve_experiment(ConfigDocument::from_string(text, "resolved.yaml", run.path()), "other");
    for (const auto& [name, entry] : again.sections.entries()) entry.used = true;
    EXPECT_EQ(again.resolved_yaml(), text);
    // The copies' paths aside, the same environment and algorithm.
    for (const ExperimentSpec::InputFile& f : spec.input_files()) {
      ComponentChoice& c = f.key.starts_with("environment.") ? again.environment : again.algorithm;
      const std::string key = f.key.substr(f.key.find('.') + 1);
      EXPECT_EQ(testing::read_text(c.params.string(key)), testing::read_text(f.source));
      c.params.set(key, f.source.string(), c.params.find(key)->where);
    }
    EXPECT_TRUE(EnvironmentRegistry::global()
                    .find(spec.environment.type)
                    ->same_def(spec.environment.params, again.environment.params));
    EXPECT_TRUE(AlgorithmRegistry::global()
                    .find(spec.algorithm.type)
                    ->same_def(spec.algorithm.params, again.algorithm.params));
    for (const auto& def : SectionRegistry::global().entries()) {
      EXPECT_TRUE(def.same(spec.sections.entries().at(def.name).value,
                           again.sections.entries().at(def.name).value))
          << def.name;
    }
  }
  EXPECT_GE(configs, 19);
}

}  // namespace
}  // namespace marl
