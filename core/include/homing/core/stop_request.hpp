#pragma once
// The process's one stop request (Ctrl-C / SIGTERM): set from a signal handler, read by
// whatever long work can end early, from a frame loop down to loading a large target.
namespace homing::core {

void RequestStop();  // async-signal-safe
bool StopRequested();
void ClearStopRequest();

}  // namespace homing::core
