#pragma once
// Exit status of every subcommand: 0 success, 2 bad input (the user can fix it), 1 our fault.

#include "data/InputError.h"  // InputError: what exits with kExitBadInput

namespace nebula {

constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

}  // namespace nebula
