#pragma once
// The error for problems with what the user gave us (files, arguments, output folder): every
// command reports it and exits 2 (app/ExitCodes.h). Defined here, below every layer that reads
// user files, so the file formats and the scene set-up can throw it too.

#include <stdexcept>

namespace nebula {

class InputError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

}  // namespace nebula
