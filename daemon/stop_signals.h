// SIGINT and SIGTERM for afmd: the first asks the daemon to stop (it
// finishes the scan in hand, snapshots and exits 0); a second while it is
// still stopping means the operator will not wait, so the process exits at
// once with 128 + the signal's number, as a shell reports a killed job. The
// last snapshot on disk stays as it was: snapshots are written to a
// temporary file and renamed into place.
#pragma once

namespace afmd {

// Installs the handlers (SA_RESTART off, so blocking waits return EINTR).
void install_stop_signals();

// What the handler does for signal sig, for tests: the first call stops the
// daemon, any later one _exits. Async-signal-safe.
void on_stop_signal(int sig);

} // namespace afmd
