// SPDX-License-Identifier: Apache-2.0
#include "task/phase.hpp"

#include "model/enum_names.hpp"

namespace hfpc::task {

namespace {
constexpr std::array<EnumName<Phase>, 10> kPhaseNames{{{Phase::approach, "approach"},
                                                       {Phase::contact, "contact"},
                                                       {Phase::task, "task"},
                                                       {Phase::release, "release"},
                                                       {Phase::grasp, "grasp"},
                                                       {Phase::retreat, "retreat"},
                                                       {Phase::done, "done"},
                                                       {Phase::safe_stop, "safe_stop"},
                                                       {Phase::move, "move"},
                                                       {Phase::hand, "hand"}}};
}  // namespace

const char* to_string(Phase phase) { return enum_name(kPhaseNames, phase); }

}  // namespace hfpc::task
