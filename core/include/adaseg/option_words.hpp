// The words that name the values of each enumerated option, in one place for the command
// line, the Python module and the MeshLab filter ("pca", "robust", ... as in --normals).
#pragma once

#include "adaseg/segment.hpp"

#include <array>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace adaseg {

template <class Enum>
struct OptionWords;  // list: the words and their values, in the order front ends show them

template <>
struct OptionWords<NormalMethod> {
  static constexpr std::array<std::pair<const char*, NormalMethod>, 3> list{
      {{"pca", NormalMethod::Pca}, {"robust", NormalMethod::Robust}, {"ceres", NormalMethod::Ceres}}};
};
template <>
struct OptionWords<Reweighting> {
  static constexpr std::array<std::pair<const char*, Reweighting>, 2> list{
      {{"welsch", Reweighting::Welsch}, {"stationary", Reweighting::Stationary}}};
};
template <>
struct OptionWords<NoiseRelocation> {
  static constexpr std::array<std::pair<const char*, NoiseRelocation>, 2> list{
      {{"off", NoiseRelocation::Off}, {"on", NoiseRelocation::On}}};
};
template <>
struct OptionWords<CurvatureGain> {
  static constexpr std::array<std::pair<const char*, CurvatureGain>, 2> list{
      {{"one", CurvatureGain::One}, {"printed", CurvatureGain::Printed}}};
};
template <>
struct OptionWords<ConnectivityRule> {
  static constexpr std::array<std::pair<const char*, ConnectivityRule>, 2> list{
      {{"mutual", ConnectivityRule::Mutual}, {"own", ConnectivityRule::Own}}};
};
template <>
struct OptionWords<NormalReference> {
  static constexpr std::array<std::pair<const char*, NormalReference>, 2> list{
      {{"current", NormalReference::CurrentSeed}, {"segment", NormalReference::SegmentSeed}}};
};
template <>
struct OptionWords<SmallSegmentPolicy> {
  static constexpr std::array<std::pair<const char*, SmallSegmentPolicy>, 3> list{
      {{"merge", SmallSegmentPolicy::Merge},
       {"unassign", SmallSegmentPolicy::Unassign},
       {"keep", SmallSegmentPolicy::Keep}}};
};

// The words of an option, in order.
template <class Enum>
std::vector<std::string> option_words() {
  std::vector<std::string> out;
  for (const auto& entry : OptionWords<Enum>::list) out.emplace_back(entry.first);
  return out;
}

// The word of a value.
template <class Enum>
const char* option_word(Enum value) {
  for (const auto& [word, v] : OptionWords<Enum>::list)
    if (v == value) return word;
  return "?";
}

// Position of a value in the list (for front ends that pick by index, as MeshLab does).
template <class Enum>
int option_index(Enum value) {
  for (std::size_t k = 0; k < OptionWords<Enum>::list.size(); ++k)
    if (OptionWords<Enum>::list[k].second == value) return static_cast<int>(k);
  return 0;
}

// The value a word names; std::invalid_argument "option: 'word' is not one of a, b" otherwise.
template <class Enum>
Enum parse_option(const std::string& option, const std::string& word) {
  std::string names;
  for (const auto& [name, value] : OptionWords<Enum>::list) {
    if (word == name) return value;
    names += (names.empty() ? "" : ", ") + std::string(name);
  }
  throw std::invalid_argument(option + ": '" + word + "' is not one of " + names);
}

}  // namespace adaseg
