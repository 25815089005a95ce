#pragma once
namespace vb::cli {
// Parses the command line and runs a sub-command; returns the process exit code:
// 0 success, 1 a failed check or a differing diff, 2 bad input or a run that stopped on error.
int main(int argc, char** argv);
}
