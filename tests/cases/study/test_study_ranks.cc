// A study spread over MPI ranks gives the study of one rank; every run
// records its CPU time beside its wall-clock.
#include <tests/cases/cli_helpers.h>
#include <tests/cases/study/study_helpers.h>

#include <cases/io/external_program.h>

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>
#include <set>
#include <string>

using namespace rockfill::testing;
using nlohmann::json;

namespace
{
  json
  read_json(const std::string &file)
  {
    std::ifstream in(file);
    return json::parse(in);
  }

  /// The study without what says how it ran and how long it took: the
  /// command, the timing and split, every wall-clock and CPU time, and the
  /// Pareto front of (wall-clock, error).
  json
  without_run_record(json j)
  {
    static const std::set<std::string> keys = {"command",
                                               "timing",
                                               "jobs",
                                               "mpi_ranks",
                                               "wall_clock_s",
                                               "process_wall_clock_s",
                                               "cpu_time_s",
                                               "pareto"};
    if (j.is_object())
      {
        json out = json::object();
        for (auto it = j.begin(); it != j.end(); ++it)
          if (keys.count(it.key()) == 0)
            out[it.key()] = without_run_record(it.value());
        return out;
      }
    if (j.is_array())
      {
        json out = json::array();
        for (const auto &x : j)
          out.push_back(without_run_record(x));
        return out;
      }
    return j;
  }
} // namespace

TEST_CASE("study over 2 MPI ranks: each rank its share of the runs, the "
          "same study.json as on one rank, CPU time per run",
          "[study][ensemble][mpi]")
{
  TempDir dir;
  write_crushing_study(dir, "  set replicates = 3\n  set seed = 11\n");
  const auto one =
    run_rockfill("study ens.prm --output one --threads 1 --quiet", dir);
  INFO(one.out << one.err);
  REQUIRE(one.status == 0);

  // openmpi-bin is one of scripts/setup.sh's packages
  const std::string mpirun = rockfill::cases::find_in_path("mpirun");
  REQUIRE_FALSE(mpirun.empty());
  const auto two = run_program(mpirun,
                               "--allow-run-as-root --oversubscribe -np 2 '" +
                                 std::string(ROCKFILL_EXECUTABLE) +
                                 "' study ens.prm --output two --threads 1",
                               dir);
  INFO(two.out << two.err);
  REQUIRE(two.status == 0);
  // rank 1 ran runs 1, 3 and 5 of the six (2 variants x 3 replicates)
  CHECK(two.out.find("rockfill study (rank 1): [3/3]") != std::string::npos);
  CHECK(two.out.find("rockfill study (rank 0): [3/3]") != std::string::npos);

  const json a = read_json(dir / "one/study.json");
  const json b = read_json(dir / "two/study.json");
  CHECK(a.at("mpi_ranks") == 1);
  CHECK(b.at("mpi_ranks") == 2);
  CHECK(b.at("threads_per_run") == 1);
  // every run's figures bit for bit (JSON numbers printed to round trip)
  CHECK(without_run_record(a).dump(1) == without_run_record(b).dump(1));
  CHECK(a.at("variants").at(1).at("metrics").at("F_f_N").at("n") == 3);

  // CPU time of each run: positive, at most its process's wall-clock on
  // its one thread (+ 50 ms of clock granularity)
  for (const json *study : {&a, &b})
    for (const auto &run : study->at("runs"))
      {
        const double cpu  = run.at("cpu_time_s").get<double>();
        const double wall = run.at("process_wall_clock_s").get<double>();
        INFO(run.at("name") << ": cpu " << cpu << " s, wall " << wall << " s");
        CHECK(cpu > 0.0);
        CHECK(cpu <= wall + 0.05);
      }
}
