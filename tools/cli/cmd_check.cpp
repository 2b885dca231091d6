// `fluidbed check CASE.json [--overlay FILE ...] [--set /ptr=value ...] [--print-merged]`: validates a case and prints
// nothing but its errors (exit 2) unless asked to; `--print-reference` / `--print-schema` / `--print-json-schema` print the
// case-key reference (Markdown, docs/case-reference.md), the schema itself, or the case format as a
// standard JSON Schema (case/json_schema.hpp).
#include <iostream>

#include "args.hpp"
#include "case/case.hpp"
#include "case/json_schema.hpp"
#include "commands.hpp"
#include "registry/registry.hpp"

namespace fluidbed::cli {

int cmd_check(const Tokens& tokens) {
  const ArgSpec spec{
      "check",
      {{"--overlay", "FILE", "a JSON merge patch on the case, after its extends chain, before --set (repeatable)"},
       {"--set", "/json/pointer=value", "override one case key (repeatable)"},
       {"--print-merged", "", "print the merged case (extends, overrides, every default) as JSON"},
       {"--print-reference", "", "print the case-key reference (Markdown, docs/case-reference.md)"},
       {"--print-schema", "", "print the case schema (fluidbed's own form, core/case/schema.json)"},
       {"--print-json-schema", "", "print the case format as a JSON Schema (draft 2020-12) for editors"}},
      0,
      1,
      "fluidbed check CASE.json [--overlay FILE ...] [--set /json/pointer=value ...] [--print-merged] | "
      "fluidbed check --print-reference | --print-schema | --print-json-schema",
      "Validates a case and prints nothing but its errors (every one at once) unless asked to.",
      "  CASE.json  the case file\n",
      "fluidbed check cases/mema2020/ar4_mp.json --set /fluid/inlet/u_over_umf=2.0",
      "0 valid, 2 invalid (one error: line per problem)"};
  const Args args(spec, tokens);
  const int prints = args.flag("--print-reference") + args.flag("--print-schema") + args.flag("--print-json-schema");
  if (prints > 0) {
    if (!args.positional().empty() || args.flag("--print-merged") || args.has("--set") || args.has("--overlay") ||
        prints > 1)
      throw InputError(
          "fluidbed check: --print-reference, --print-schema and --print-json-schema take nothing else; usage: " +
          spec.usage);
    if (args.flag("--print-reference"))
      std::cout << case_reference_markdown();
    else if (args.flag("--print-schema"))
      std::cout << case_schema().dump(2) << "\n";
    else
      std::cout << case_json_schema(&plugin_registry()).dump(2) << "\n";
    return 0;
  }
  if (args.positional().size() != 1) throw InputError("fluidbed check: expected the case file; usage: " + spec.usage);
  std::vector<std::filesystem::path> overlays;
  for (const auto& f : args.values("--overlay")) overlays.emplace_back(f);
  const Case c = load_case(args.positional()[0], args.values("--set"), &plugin_registry(), overlays);
  if (args.flag("--print-merged")) std::cout << c.json().dump(2) << "\n";
  return 0;
}

}  // namespace fluidbed::cli
