// What a run's bytes depend on besides its config and seed: the code that computes them, the
// compiler and its flags (the vector instructions it used: -march=native takes the build
// machine's), the CPU the run runs on (glibc's libm picks its routines by the CPU's features
// at run time) and the libraries (the Debian packages of MuJoCo, Eigen, OSMesa). ThisBuild()
// says what it can of them; two runs of one config repeat bit for bit when their builds have
// the same Flavour() and their code computes the same (the same binary always does).
#pragma once

#include <string>

namespace clrvis {

struct BuildInfo {
  std::string version;   // the project's
  std::string commit;    // the source's git commit when it was configured ("-dirty" if changed)
  std::string compiler;  // its name and version
  std::string flags;     // the build type and C++ flags
  std::string isa;       // vector instruction sets compiled in
  std::string cpu;       // vector instruction sets of this machine's CPU
  std::string binary;    // CRC-32 of this program's file, in hex

  // compiler, flags, compiled and run-time instruction sets: what must match for the bytes to
  std::string Flavour() const;
};

// This program's build, on this machine.
BuildInfo ThisBuild();

}  // namespace clrvis
