#pragma once
// The folder of one rig run: its configs, records and logs. A temporary one
// (TMPDIR, else /tmp) unless the user names one to keep.

#include <string>

namespace ehs::services {

// `keep` when it is not empty, else a new ehs-rig-XXXXXX folder. Throws
// std::runtime_error when it cannot be created.
std::string make_work_dir(const std::string& keep);

// Removes the files a run writes there, then the folder (only when it is then
// empty: nothing the user put there is removed).
void remove_work_dir(const std::string& dir);

}  // namespace ehs::services
