// SPDX-License-Identifier: Apache-2.0
#pragma once
// The one configuration check of hfpc: every validate()/configure() reports a bad value the same way,
//   "<scope>: <field> = <value> is invalid; allowed: <allowed>"
// (without " = <value>" when the value is not a single number), as std::invalid_argument. A file makes one
// `constexpr Require require{"<scope>"};` in its anonymous namespace and calls require(ok, field, allowed[, value]).
#include <sstream>
#include <stdexcept>
#include <string_view>

#include "model/bound.hpp"

namespace hfpc {

class Require {
 public:
  /// field_prefix goes before every field name (e.g. "faults." for the fault block of sim::WorldConfig).
  explicit constexpr Require(std::string_view scope, std::string_view field_prefix = {})
      : scope_(scope), field_prefix_(field_prefix) {}
  void operator()(bool ok, std::string_view field, std::string_view allowed) const {
    if (!ok) fail(field, allowed, nullptr);
  }
  void operator()(bool ok, std::string_view field, std::string_view allowed, double value) const {
    if (!ok) fail(field, allowed, &value);
  }
  /// The value within a declared Bound; the message's allowed range is the bound's own text.
  void operator()(const Bound& bound, std::string_view field, double value) const {
    if (!bound.contains(value)) fail(field, bound.text(), &value);
  }

 private:
  [[noreturn]] void fail(std::string_view field, std::string_view allowed, const double* value) const {
    std::ostringstream message;
    message << scope_ << ": " << field_prefix_ << field;
    if (value != nullptr) message << " = " << *value;
    message << " is invalid; allowed: " << allowed;
    throw std::invalid_argument(message.str());
  }
  std::string_view scope_;
  std::string_view field_prefix_;
};

}  // namespace hfpc
