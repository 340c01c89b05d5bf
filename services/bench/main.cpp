// dg-bench SUBCOMMAND [flags]: every benchmark of the project behind one binary, so that a person
// finds them all with `dg-bench --help`. Each subcommand prints a table and can write JSON.
#include <cstdio>
#include <cstring>
#include <exception>
#include <vector>

struct Bench {
  const char* name;
  const char* what;
  int (*run)(int argc, char** argv);
};

int bench_minco(int argc, char** argv);
int bench_map(int argc, char** argv);
int bench_paas(int argc, char** argv);
int bench_guidance(int argc, char** argv);
int bench_missions(int argc, char** argv);
int bench_gap(int argc, char** argv);
int bench_soak(int argc, char** argv);
int bench_laplacian(int argc, char** argv);
int bench_disturbance(int argc, char** argv);
int bench_scale(int argc, char** argv);

static const std::vector<Bench> kBenches = {
    {"minco", "MINCO solve+gradient, fixed-size and any-dimension, and L-BFGS timings (issues 4, 34)", bench_minco},
    {"map", "local ESDF, OctoMap insert and mapper load (issue 5)", bench_map},
    {"paas", "PAAS partition+scale+assign timings and quality (issue 3)", bench_paas},
    {"guidance", "DVS search + optimization cycle time (issue 6)", bench_guidance},
    {"missions", "every shipped scenario in the in-process runner (issue 7)", bench_missions},
    {"gap", "success rate and flight time through narrow gaps, per method (issue 8)", bench_gap},
    {"soak", "missions between processes (dg-launch) under random stalls of a service or host", bench_soak},
    {"laplacian", "the SF baseline's Laplacian formation cost per sample, 40 to 100 drones (issue 34)",
     bench_laplacian},
    {"disturbance", "hover and localisation error of each disturbance level (issue 29)", bench_disturbance},
    {"scale", "cost per drone against swarm size, 10 to 1000 drones, in the in-process runner (issue 34)", bench_scale},
};

static int usage(FILE* out) {
  std::fprintf(out, "usage: dg-bench SUBCOMMAND [flags]   (dg-bench SUBCOMMAND --help for flags)\n\n");
  for (const Bench& b : kBenches) std::fprintf(out, "  %-10s %s\n", b.name, b.what);
  return out == stdout ? 0 : 2;
}

int main(int argc, char** argv) {
  if (argc < 2) return usage(stderr);
  if (!std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) return usage(stdout);
  for (const Bench& b : kBenches)
    if (!std::strcmp(argv[1], b.name)) {
      // A bad scenario file or parameter is the user's input: say which, and exit 2, rather than abort.
      try {
        return b.run(argc - 1, argv + 1);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "dg-bench %s: %s\n", b.name, e.what());
        return 2;
      }
    }
  std::fprintf(stderr, "dg-bench: unknown subcommand '%s'\n", argv[1]);
  return usage(stderr);
}
