#include "dodge/params/table_doc.hpp"

namespace dodge::params {
namespace {

// Table cells: a '|' in a purpose (|v|) would end the cell.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

}  // namespace

void print_doc_sections(std::ostream& out, const std::vector<DocSection>& sections,
                        const std::string& heading) {
  for (const DocSection& s : sections) {
    if (s.rows.empty()) continue;
    std::string purpose = s.purpose;
    if (!purpose.empty()) purpose[0] = static_cast<char>(std::toupper(purpose[0]));
    out << "\n" << heading << " " << s.path << "\n\n" << purpose << ".\n\n";
    out << "| key | type | unit | range | default | purpose |\n";
    out << "| --- | --- | --- | --- | --- | --- |\n";
    for (const DocRow& r : s.rows)
      out << "| `" << r.key << "` | " << r.type << " | " << cell(r.unit) << " | "
          << cell(r.range) << " | " << cell(r.value) << " | " << cell(r.purpose) << " |\n";
  }
}

}  // namespace dodge::params
