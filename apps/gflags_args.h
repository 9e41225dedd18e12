#ifndef LRFCAL_APPS_GFLAGS_ARGS_H_
#define LRFCAL_APPS_GFLAGS_ARGS_H_

// How lrfcal's two programs (lrfcal, lrfcal_study) set their gflags from the
// command line: split by cli::ParseFlagArgs and checked by
// cli::FlagValueProblem (apps/cli_args.h, which a fuzz target runs), then
// set one by one, rather than by gflags' parser (which exits 1), so that an
// unknown flag, a bad value or a stray argument is bad input like any other:
// one stderr line, exit 2.

#include <gflags/gflags.h>

#include <functional>
#include <string>
#include <vector>

namespace lrfcal {

// Sets the flags 'args' give. 'known' says which registered flags the
// program takes; 'program' ("lrfcal") starts each stderr line and 'help'
// ("lrfcal calibrate --help") is what an unknown flag's line suggests.
// False once one error line is printed; a flag given twice gets a warning
// line and its last value.
bool SetFlagsFromArgs(
    const std::vector<std::string>& args, const std::string& program,
    const std::string& help,
    const std::function<bool(const gflags::CommandLineFlagInfo&)>& known);

}  // namespace lrfcal

#endif  // LRFCAL_APPS_GFLAGS_ARGS_H_
