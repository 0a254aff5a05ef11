// Running the rockfill executable from a test: exit status, stdout and
// stderr, in a fresh temporary folder.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace rockfill::testing
{
  /// A fresh temporary folder, removed at the end of the test.
  class TempDir
  {
  public:
    TempDir()
    {
      std::string tmpl =
        (std::filesystem::temp_directory_path() / "rockfill_test_XXXXXX")
          .string();
      path_ = mkdtemp(tmpl.data());
    }
    ~TempDir()
    {
      std::error_code ec;
      std::filesystem::remove_all(path_, ec);
    }
    const std::string &
    path() const
    {
      return path_;
    }
    std::string
    operator/(const std::string &name) const
    {
      return (std::filesystem::path(path_) / name).string();
    }
    /// Writes a file in the folder and returns its path.
    std::string
    write(const std::string &name, const std::string &text) const
    {
      const std::string p = *this / name;
      std::ofstream(p, std::ios::binary) << text;
      return p;
    }
    /// Number of entries in the folder.
    std::size_t
    n_entries() const
    {
      std::size_t n = 0;
      for (const auto &e : std::filesystem::directory_iterator(path_))
        {
          (void)e;
          ++n;
        }
      return n;
    }

  private:
    std::string path_;
  };

  struct CommandResult
  {
    int         status = -1;
    std::string out, err;
  };

  inline std::string
  slurp(const std::string &path)
  {
    std::ifstream     in(path);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }

  /// Runs `PROGRAM ARGS` in folder `cwd` (ARGS already shell-quoted).
  inline CommandResult
  run_program(const std::string &program,
              const std::string &args,
              const TempDir     &cwd)
  {
    const std::string out = cwd / ".stdout", err = cwd / ".stderr";
    const std::string cmd = "cd '" + cwd.path() + "' && '" + program + "' " +
                            args + " > '" + out + "' 2> '" + err + "'";
    const int     raw = std::system(cmd.c_str());
    CommandResult r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out    = slurp(out);
    r.err    = slurp(err);
    std::filesystem::remove(out);
    std::filesystem::remove(err);
    return r;
  }

  /// Runs `rockfill ARGS` in folder `cwd` (ARGS already shell-quoted).
  inline CommandResult
  run_rockfill(const std::string &args, const TempDir &cwd)
  {
    return run_program(ROCKFILL_EXECUTABLE, args, cwd);
  }
} // namespace rockfill::testing
