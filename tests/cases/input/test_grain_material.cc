// Grain material files: written and read back exactly, the same campaign
// from a material file as from the same values in the scene, and every
// bad material refused (exit status 2, the problem named, nothing
// written) -- by `rockfill run` and by a study before any variant runs.
#include <tests/cases/cli_helpers.h>

#include <cases/input/grain_material.h>
#include <cases/study/study.h>

#include <catch2/catch.hpp>

#include <filesystem>
#include <regex>
#include <sstream>
#include <string>

using namespace rockfill::testing;
using rockfill::cases::CsvData;
using rockfill::cases::GrainSceneParameters;

namespace
{
  const std::string campaign_material =
    "# the shipped campaign's grains\n"
    "subsection grains\n"
    "  set member radius ratio    = 0.2\n"
    "  set clump size ratio       = 0.35\n"
    "  set bond radius multiplier = 0.5\n"
    "  set bond stiffness unit    = per bond\n"
    "  set bond normal stiffness  = 2e10\n"
    "  set bond shear stiffness   = 2e10\n"
    "  set bond tensile strength  = 1.670235556e6\n"
    "  set bond shear strength    = 1.670235556e6\n"
    "  set strength distribution  = weibull\n"
    "  set strength spread        = 0.8074301822\n"
    "end\n";

  /// cases/crushing_campaign.prm with `grains_lines` in subsection grains
  /// instead of its material file
  std::string
  campaign_with_grains(const std::string &grains_lines)
  {
    std::string s =
      slurp(std::string(ROCKFILL_SOURCE_DIR) + "/cases/crushing_campaign.prm");
    const std::string line =
      "  set material file = materials/crushing_paper.prm\n";
    const auto at = s.find(line);
    REQUIRE(at != std::string::npos);
    return s.replace(at, line.size(), grains_lines);
  }

  /// the set lines of a material file (its subsection grains' body)
  std::string
  material_lines(const std::string &material)
  {
    std::istringstream in(material);
    std::string        line, out;
    while (std::getline(in, line))
      if (line.find("  set ") == 0)
        out += line + "\n";
    return out;
  }

  const std::string few_tests =
    " --set 'campaign/tests per class=4' --set output/plots=false --quiet";

  GrainSceneParameters
  parsed(const std::vector<rockfill::cases::Assignment> &a)
  {
    dealii::ParameterHandler prm;
    GrainSceneParameters     g;
    g.declare(prm);
    rockfill::cases::apply_assignments(prm, a);
    g.check(true);
    return g;
  }
} // namespace

TEST_CASE("grain material: written and read back bit for bit", "[material]")
{
  TempDir    dir;
  const auto g = parsed(rockfill::cases::read_grain_material(
    dir.write("m.prm", campaign_material)));
  // values that need all 17 digits survive the text
  auto h             = g;
  h.tensile_strength = 1.0 / 3.0 * 5e6;
  h.spread           = 0.1 + 0.2;
  h.clump_size_ratio = 0.35;
  std::ostringstream out;
  rockfill::cases::write_grain_material(out, h, "# test\n");
  const auto back =
    parsed(rockfill::cases::read_grain_material(dir.write("w.prm", out.str())));
  CHECK(back.tensile_strength == h.tensile_strength);
  CHECK(back.shear_strength == h.shear_strength);
  CHECK(back.spread == h.spread);
  CHECK(back.normal_stiffness == 2e10);
  CHECK(back.clump_size_ratio == 0.35);
  CHECK(back.builder.member_ratio == 0.2);
  CHECK(back.distribution == "weibull");
  CHECK(back.radius_multiplier == 0.5);
}

TEST_CASE("grain material: a campaign reading the material crushes the same "
          "grains as the scene with the same values, the calibration "
          "writes the material it calibrated",
          "[material]")
{
  // the shipped campaign reads its material; the same values in the scene
  TempDir           dir;
  const std::string shipped = slurp(std::string(ROCKFILL_SOURCE_DIR) +
                                    "/cases/materials/crushing_paper.prm");
  dir.write("inline.prm", campaign_with_grains(material_lines(shipped)));
  dir.write("m.prm", shipped);
  dir.write("with_material.prm",
            campaign_with_grains("  set material file = m.prm\n"));
  const auto a =
    run_rockfill("run '" + std::string(ROCKFILL_SOURCE_DIR) +
                   "/cases/crushing_campaign.prm' --output a" + few_tests,
                 dir);
  INFO(a.err);
  REQUIRE(a.status == 0);
  const auto b = run_rockfill("run inline.prm --output b" + few_tests, dir);
  INFO(b.err);
  REQUIRE(b.status == 0);
  const auto ta = CsvData::read(dir / "a/tests.csv");
  const auto tb = CsvData::read(dir / "b/tests.csv");
  REQUIRE(ta.rows.size() == 16);
  REQUIRE(tb.rows.size() == 16);
  for (std::size_t k = 0; k < 16; ++k)
    {
      CHECK(ta.rows[k][ta.column("F_f_N")] == tb.rows[k][tb.column("F_f_N")]);
      CHECK(ta.rows[k][ta.column("clumps")] == tb.rows[k][tb.column("clumps")]);
    }

  // two calibration campaigns: material.prm holds the last one's bonds
  const auto c = run_rockfill(
    "run with_material.prm --output c --set calibration/enabled=true --set "
    "'calibration/max iterations=2'" +
      few_tests,
    dir);
  INFO(c.err);
  REQUIRE(c.status == 0);
  const auto m =
    parsed(rockfill::cases::read_grain_material(dir / "c/material.prm"));
  const auto cal = CsvData::read(dir / "c/calibration.csv");
  REQUIRE(cal.rows.size() == 2);
  CHECK(
    m.tensile_strength ==
    Approx(cal.rows[1][cal.column("bond_tensile_strength_Pa")]).epsilon(1e-9));
  CHECK(m.spread ==
        Approx(cal.rows[1][cal.column("bond_strength_modulus")]).epsilon(1e-9));
  CHECK(m.tensile_strength !=
        parsed(rockfill::cases::read_grain_material(dir / "m.prm"))
          .tensile_strength); // scaled once
  CHECK(m.clump_size_ratio == 0.35);
  CHECK(m.normal_stiffness == 2e10);
}

TEST_CASE("grain material: missing, malformed or inconsistent materials are "
          "refused (exit 2, the problem named, nothing written)",
          "[material][bad-input]")
{
  TempDir dir;
  dir.write("scene.prm", campaign_with_grains("  set material file = m.prm\n"));
  auto expect = [&](const std::string &material,
                    const std::string &needle,
                    const std::string &extra = "") {
    if (!material.empty())
      dir.write("m.prm", material);
    else
      std::filesystem::remove(dir / "m.prm");
    const auto r =
      run_rockfill("run scene.prm --output out --quiet" + extra, dir);
    INFO("material:\n" << material << "\nstderr: " << r.err);
    CHECK(r.status == 2);
    CHECK(r.err.find(needle) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "out"));
  };
  auto with = [&](const std::string &from, const std::string &to) {
    std::string m = campaign_material;
    m.replace(m.find(from), from.size(), to);
    return m;
  };
  expect("", "grains/material file: ");
  expect(with("end\n", ""), "subsection 'grains' has no 'end'");
  expect(with("  set strength spread        = 0.8074301822\n", ""),
         "grains/strength spread is missing (a material names every "
         "property; strength distribution = weibull needs its spread)");
  expect(with("  set bond shear strength    = 1.670235556e6\n", ""),
         "grains/bond shear strength is missing");
  expect(with("  set member radius ratio    = 0.2\n",
              "  set member radius ratio    = 0.5\n"),
         "grains/member radius ratio = 0.500000 gives 1 member per grain");
  expect(with("  set clump size ratio       = 0.35\n",
              "  set clump size ratio       = 0\n"),
         "grains/clump size ratio must be > 0");
  expect(with("subsection grains\n",
              "subsection grains\n  set enabled = true\n"),
         "'grains/enabled' is not a property of a grain material");
  expect(with("  set bond normal stiffness  = 2e10\n",
              "  set bond normal stiffness  = stiff\n"),
         "'grains/bond normal stiffness' = 'stiff'");
  // the scene sets a property of the material as well
  expect(campaign_material,
         "--set: parameter 'grains/bond tensile strength' is set by the "
         "material (grains/material file = m.prm)",
         " --set 'grains/bond tensile strength=2e6'");
  expect(campaign_material,
         "parameter 'crushing/clump size ratio' is set by the material",
         " --set 'crushing/clump size ratio=0.3'");
}

TEST_CASE("grain material: an oedometer refuses a material calibrated at "
          "another bond stiffness than its humidity's, a study refuses it "
          "before any variant runs",
          "[material][bad-input]")
{
  TempDir dir;
  dir.write("m.prm", campaign_material); // calibrated at 2e10 N/m
  std::string oed =
    slurp(std::string(ROCKFILL_SOURCE_DIR) + "/cases/oedometer_small.prm");
  oed = std::regex_replace(
    oed,
    std::regex("\\s*set (member radius ratio|clump "
               "size|bond radius multiplier|bond tensile strength|bond "
               "shear strength)\\s*=[^\\n]*"),
    "");
  oed.replace(oed.find("subsection grains\n"),
              18,
              "subsection grains\n  set material file = m.prm\n");
  dir.write("oed.prm", oed);
  const auto r = run_rockfill("run oed.prm --output out --quiet", dir);
  INFO(r.err);
  CHECK(r.status == 2);
  CHECK(r.err.find("grains/material file = m.prm was calibrated at bond "
                   "stiffness 2e+10 N/m (per bond); humidity/relative "
                   "humidity = 100 gives 9.5e+07 N/m per bond") !=
        std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "out"));

  // a study of two humidities whose RH 50 variant reads a missing material
  dir.write("study.prm",
            "subsection study\n  set base scene = oed.prm\n  set reference = "
            "a\nend\nsubsection variant a\n  set humidity/relative humidity "
            "= 100\nend\nsubsection variant b\n  set grains/material file = "
            "none.prm\nend\n");
  const auto s = run_rockfill("study study.prm --output sout --quiet", dir);
  INFO(s.err);
  CHECK(s.status == 2);
  CHECK(s.err.find("variant 'b'") != std::string::npos);
  CHECK(s.err.find("none.prm") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(dir / "sout"));
}
