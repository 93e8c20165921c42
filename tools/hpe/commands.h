// Every `hpe` subcommand: one folder under tools/ each, one entry point each.
// argv[0] is the subcommand's name; the entry returns the process exit code.
#pragma once

namespace hpe::tools {

int RunInfo(int argc, char** argv);
int RunBlob(int argc, char** argv);
int RunRun(int argc, char** argv);
int RunCalib(int argc, char** argv);
int RunStereo(int argc, char** argv);
int RunCascade(int argc, char** argv);  // builds with pugixml (the host)
int RunDetect(int argc, char** argv);
int RunInstall(int argc, char** argv);
int RunSynth(int argc, char** argv);  // host tools only (HPE_HOST_TOOLS)
int RunBench(int argc, char** argv);  // host tools only
int RunTrain(int argc, char** argv);  // host tools only (tools/train)
int RunEval(int argc, char** argv);   // host tools only (tools/eval)

}  // namespace hpe::tools
