// How long loading the MakeHuman template takes (base.obj, skeleton, skin weights, target
// index, landmarks), and how fast bodies are composed and generated.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

#include "body/data_dir.h"
#include "body/makehuman.h"
#include "body/population.h"

using namespace bodyspace;

static double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int main() {
  const auto location = body::find_makehuman_data();
  std::vector<double> load;
  for (int run = 0; run < 5; ++run) {
    const auto t0 = std::chrono::steady_clock::now();
    body::MakeHuman model(location);
    load.push_back(since(t0));
  }
  std::sort(load.begin(), load.end());
  std::printf("template load (base.obj + rig + weights + target index): best %.3f s  median %.3f s\n", load.front(), load[2]);

  body::MakeHuman model(location);
  body::MacroParameters p;
  p.gender = 0.9;
  p.age = 0.6;
  p.muscle = 0.7;
  p.weight = 0.4;
  p.height = 0.7;
  auto t0 = std::chrono::steady_clock::now();
  model.compose(p);
  const double first = since(t0);
  t0 = std::chrono::steady_clock::now();
  const int n = 50;
  for (int i = 0; i < n; ++i) model.compose(p);
  std::printf("compose a body: first %.3f s (parses its targets), then %.4f s each\n", first, since(t0) / n);

  const auto dir = std::filesystem::temp_directory_path() / "bodyspace-bench-population";
  body::PopulationOptions o;
  o.count = 100;
  o.seed = 3;
  t0 = std::chrono::steady_clock::now();
  body::generate_population(model, o, dir);
  const double gen = since(t0);
  std::filesystem::remove_all(dir);
  std::printf("generate 100 bodies (solve stature and BMI, write PLY): %.2f s, %.1f bodies/s\n", gen, o.count / gen);
  return 0;
}
