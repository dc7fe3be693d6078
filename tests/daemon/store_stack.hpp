// The daemon's store as most daemon tests build it: a temporary database file and the job
// and series stores over it, in the order they must be destroyed in reverse.
#pragma once

#include "daemon_test_support.hpp"
#include "store/database.hpp"
#include "store/job_store.hpp"
#include "store/series_store.hpp"

namespace granlab::daemon::test {

struct StoreStack {
  TempDatabase tmp;
  Database db{tmp.path()};
  JobStore jobs{db};
  SeriesStore series{db};
};

}  // namespace granlab::daemon::test
