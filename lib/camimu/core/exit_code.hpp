// The exit codes (docs/design.md §2), for the commands and for batch's per-job codes.
#pragma once

namespace camimu {

enum ExitCode : int {
  kExitOk = 0,
  kExitInternal = 1,
  kExitInput = 2,
  kExitUntrustworthy = 3,
  kExitGateFailed = 4,
};

}  // namespace camimu
