// Case-file texts for tests: the keys a case must set (its gear pair, material and load, here
// the seed's Table 1 pair) added to a fragment that sets what the test is about.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace gearval::test {

// `text` with every required key it does not set: appended at the end of its section if the
// text has that section (lines above keep their numbers), else as a new section at the end.
inline std::string complete_case(std::string text) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> required = {
      {"gear_pair",
       {"teeth_pinion = 16", "teeth_wheel = 24", "module_mm = 4.5", "face_width_mm = 14", "pressure_angle_deg = 20",
        "bore_radius_pinion_mm = 20", "bore_radius_wheel_mm = 20"}},
      {"material", {"youngs_modulus_GPa = 210", "poisson_ratio = 0.3"}},
      {"operation", {"torque_Nm = 302"}}};
  if (!text.empty() && text.back() != '\n') text += '\n';
  for (const auto& [section, keys] : required) {
    const std::string header = "[" + section + "]\n";
    const auto at = text.find(header);
    const std::size_t begin = at == std::string::npos ? text.size() : at + header.size();
    std::size_t end = text.find("\n[", begin);
    end = end == std::string::npos ? text.size() : end + 1;
    std::string add;
    for (const auto& k : keys) {
      const std::string name = k.substr(0, k.find(' '));
      if (at == std::string::npos || text.substr(begin, end - begin).find(name + " =") == std::string::npos)
        add += k + "\n";
    }
    if (at == std::string::npos) text += header + add;
    else text.insert(end, add);
  }
  return text;
}

}  // namespace gearval::test
