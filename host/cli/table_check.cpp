// walkreach table check FILE: validates any table with the firmware parser and prints
// what it holds; the kind's describer (registered by that kind's host code) checks and
// prints the content.
#include <cinttypes>
#include <cstdio>
#include <memory>
#include <string>

#include "firmware/tables/table.hpp"
#include "host/cli/command.hpp"
#include "host/common/table_file.hpp"

namespace {

int check_table(const std::string& path) {
  using namespace walkreach;
  const std::vector<std::uint8_t> image = host::read_table_file(path);
  tables::TableView view;
  const tables::TableStatus status = view.parse(image.data(), image.size());
  if (status != tables::TableStatus::ok) {
    std::fprintf(stderr, "%s: invalid table: %s: %s\n", path.c_str(), tables::name(status), tables::describe(status));
    return 1;
  }
  const tables::TableHeader& h = view.header();
  std::printf("%s: valid walkreach table, %u bytes\n", path.c_str(), h.total_size);
  std::printf("  kind          %s (layout version %u)\n", tables::name(h.kind), h.kind_version);
  std::printf("  label         %s\n", h.label);
  std::printf("  model hash    %016" PRIx64 "\n", h.model_hash);
  std::printf("  content hash  %016" PRIx64 "\n", h.content_hash);
  std::printf("  sections      %d\n", view.section_count());
  for (int i = 0; i < view.section_count(); ++i) {
    const tables::TableSection& s = view.section(i);
    std::printf("    id %3u  %-3s  %6u x %-4u\n", s.id, tables::name(s.type), s.rows(), s.columns);
  }
  if (host::TableDescriber describe = host::table_describer(h.kind)) {
    std::string error;
    if (!describe(view, error)) {
      std::fprintf(stderr, "%s: invalid %s table content: %s\n", path.c_str(), tables::name(h.kind), error.c_str());
      return 1;
    }
  }
  return 0;
}

}  // namespace

WALKREACH_COMMAND(table_check, "table check", "validate a table and print what it holds") {
  auto file = std::make_shared<std::string>();
  app.add_option("FILE", *file, "the table file")->required();
  return [file] { return check_table(*file); };
}
