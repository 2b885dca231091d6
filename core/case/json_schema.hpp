#pragma once
// The case format as a standard JSON Schema (draft 2020-12), for editors that validate and
// complete case files (`fluidbed check --print-json-schema`, docs/case-layout.md). Generated from
// the one schema (core/case/schema.json) and, with a registry, the registered models and their
// parameters. A file with `extends` is a merge patch (RFC 7386): it may leave out required keys
// and set any key to null (removed), so it is checked against a relaxed form of the same schema.
// Rules that span several keys (case.cpp, check_cross_fields) are not expressed; `fluidbed check`
// remains the full validation.
#include <nlohmann/json.hpp>

#include "registry/registry.hpp"

namespace fluidbed {

//! The JSON Schema; `registry` may be null (model names and parameters then free).
nlohmann::ordered_json case_json_schema(const ModelRegistry* registry);

}  // namespace fluidbed
