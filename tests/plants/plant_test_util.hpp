// Shared helpers of the plant tests.
#pragma once

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "common/yaml_reader.hpp"
#include "plant/plant_yaml.hpp"

namespace flcgen::sim::testing {

inline std::string data_path(const std::string& name) {
  return std::string(FLCGEN_SOURCE_DIR) + "/tests/data/plants/" + name;
}

inline YamlValue plant_section(const std::string& path) {
  const YamlValue root = YamlValue::load_file(path);
  return MapReader(root, {"plant", "reference", "disturbances"}).required("plant");
}

inline PlantDescription load_plant(const std::string& name) { return parse_plant(plant_section(data_path(name))); }

// A YAML text in a temporary file, removed when the object goes.
class TempYaml {
 public:
  explicit TempYaml(const std::string& text, const std::string& extension = ".yaml") {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string("flcgen_plants_") + info->test_suite_name() + "_" + info->name() + extension;
    std::replace(name.begin(), name.end(), '/', '_');  // parameterised tests are named Suite/Test/param
    path_ = (std::filesystem::temp_directory_path() / name).string();
    std::ofstream(path_) << text;
  }
  ~TempYaml() { std::filesystem::remove(path_); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

// The SpecError message parse_plant gives for a `plant:` section, "" if it gives none.
inline std::string plant_error(const std::string& yaml) {
  const TempYaml file(yaml);
  try {
    (void)parse_plant(plant_section(file.path()));
  } catch (const SpecError& e) {
    std::string message = e.what();
    const std::string prefix = file.path() + ":";
    if (message.rfind(prefix, 0) == 0) message = message.substr(prefix.size());
    return message;
  }
  return "";
}

}  // namespace flcgen::sim::testing
