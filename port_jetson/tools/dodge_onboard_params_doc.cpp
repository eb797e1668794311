// dodge-onboard-params-doc: prints the table of the `onboard:` section's keys (key, type, unit,
// range, default, purpose) from its parameter table (config/onboard_params.def), the generated
// part of port_jetson/README.md. The ctest jetson.readme_onboard_keys_current fails when the
// README's part differs from this output.
#include <iostream>
#include <vector>

#include "config/onboard_config.hpp"
#include "dodge/params/table_doc.hpp"

int main() {
  std::vector<dodge::params::DocSection> sections(1);
  sections[0].path = "onboard";
  sections[0].purpose = "the settings of dodge-onboard itself; every key is optional";
  dodge::params::DocWriter root(sections, "onboard");
  const dodge::onboard::OnboardConfig defaults;
  visit_params(root, defaults);
  dodge::params::print_doc_sections(std::cout, sections, "###");
  return 0;
}
