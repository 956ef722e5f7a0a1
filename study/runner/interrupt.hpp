// Ctrl-C during a study (issue 19): the first SIGINT asks the runner to stop starting cases;
// the cases already running finish and are stored, the file stays valid, and the command exits
// with code 130 and prints how to resume. A second SIGINT kills the process at once (the
// default action; the file is still valid up to its last stored case).
#pragma once

namespace tkasim::study {

// Installs the SIGINT handler (idempotent).
void installInterruptHandler();
// True once SIGINT arrived after installInterruptHandler().
bool interruptRequested();
// Forgets an interrupt and installs the handler again, for a program that runs another study
// after an interrupted one (the tests).
void clearInterruptRequest();

}  // namespace tkasim::study
