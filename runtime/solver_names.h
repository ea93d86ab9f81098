#pragma once
// The YAML names of the solver choices (solver.type, solver.method, solver.table), in one place for the
// compiler that parses them, the resolved graph.yaml that writes them and `trellis params` that lists them.

#include <optional>
#include <string>
#include <string_view>

#include "runtime/compiled_graph.h"

namespace trellis {

template <class Choice>
struct NamedChoice {
  const char* name;
  Choice value;
};

inline constexpr NamedChoice<SolverSettings::Type> kSolverTypes[] = {
    {"cvode", SolverSettings::Type::Cvode}, {"erk", SolverSettings::Type::Erk}, {"rk4", SolverSettings::Type::Rk4}};
inline constexpr NamedChoice<SolverSettings::Method> kCvodeMethods[] = {{"adams", SolverSettings::Method::Adams},
                                                                        {"bdf", SolverSettings::Method::Bdf}};
inline constexpr NamedChoice<SolverSettings::Table> kErkTables[] = {
    {"bogacki_shampine", SolverSettings::Table::BogackiShampine},
    {"zonneveld", SolverSettings::Table::Zonneveld},
    {"cash_karp", SolverSettings::Table::CashKarp},
    {"dormand_prince", SolverSettings::Table::DormandPrince}};

template <class Choice, std::size_t N>
const char* name_of(const NamedChoice<Choice> (&choices)[N], Choice value) {
  for (const auto& c : choices)
    if (c.value == value) return c.name;
  return "?";  // unreachable: every enumerator is listed
}

template <class Choice, std::size_t N>
std::optional<Choice> choice_named(const NamedChoice<Choice> (&choices)[N], std::string_view name) {
  for (const auto& c : choices)
    if (name == c.name) return c.value;
  return std::nullopt;
}

// "cvode, erk, rk4" (separator ", ") or "cvode|erk|rk4".
template <class Choice, std::size_t N>
std::string names_of(const NamedChoice<Choice> (&choices)[N], const char* separator) {
  std::string text;
  for (const auto& c : choices) text += (text.empty() ? "" : separator) + std::string(c.name);
  return text;
}

}  // namespace trellis
