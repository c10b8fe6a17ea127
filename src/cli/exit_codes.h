// facexfer — process exit codes (documented in README.md, "Exit codes").
#pragma once

namespace fx::cli {

enum ExitCode : int {
  kOk = 0,
  kInternalError = 1,     //!< a bug: an unexpected exception
  kUsage = 2,             //!< bad command line
  kInvalidInput = 3,      //!< an input file is malformed or unusable (ParseError, InvalidInputError)
  kIoError = 4,           //!< a file could not be read or written
  kProcessingFailed = 5,  //!< a stage failed on valid input (solver, no face found)
  kPartialFailure = 6,    //!< batch: some targets failed, the others are done
};

}  // namespace fx::cli
