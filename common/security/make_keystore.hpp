#pragma once
// A run's own keystore, made by the dg-keys tool: what dg-launch --secure and dg-latency --secure
// fly with, so that an emulated run is secured as a deployed one would be, with nothing prepared.
#include <string>
#include <vector>

namespace dg::security {

// `keys_tool` init and governance in `dir` (removed first), then one `enroll` per entry of
// `enrollments`, each the arguments after DIR (`--role drone --ids 0-3`). dg-keys's output goes to
// `log`. False, with the failing command logged, when dg-keys failed.
bool make_keystore(const std::string& keys_tool, const std::string& dir,
                   const std::vector<std::vector<std::string>>& enrollments, const std::string& log);

}  // namespace dg::security
