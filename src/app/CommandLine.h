#pragma once
// The command line this process was started with, shell-quoted where needed: what nebula files
// record as provenance (`command_line`), so a file says how it was made.

#include <string>

namespace nebula {

std::string currentCommandLine();

}  // namespace nebula
