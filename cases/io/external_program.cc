// Starting an external program with posix_spawn, its working folder set
// in the child: the folder's name and the arguments never pass through sh.
#include <cases/io/external_program.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fcntl.h>
#include <spawn.h>
#include <stdexcept>
#include <string_view>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

extern char **environ;

namespace rockfill::cases
{
  std::string
  find_in_path(const std::string &name)
  {
    const char *path = std::getenv("PATH");
    if (name.empty() || name.find('/') != std::string::npos || !path)
      return {};
    const std::string folders = path;
    std::size_t       begin   = 0;
    while (begin <= folders.size())
      {
        std::size_t end = folders.find(':', begin);
        if (end == std::string::npos)
          end = folders.size();
        // an empty entry of PATH is the working folder (POSIX)
        const std::string dir  = folders.substr(begin, end - begin);
        const std::string file = (dir.empty() ? "." : dir) + "/" + name;
        struct stat       st;
        if (::stat(file.c_str(), &st) == 0 && S_ISREG(st.st_mode) &&
            ::access(file.c_str(), X_OK) == 0)
          return file;
        begin = end + 1;
      }
    return {};
  }

  namespace
  {
    /// environ, less an MPI launcher's variables if the options say so
    std::vector<char *>
    child_environment(const SpawnOptions &options)
    {
      std::vector<char *> env;
      for (char **e = environ; *e != nullptr; ++e)
        {
          const std::string_view var(*e);
          bool                   mpi = false;
          for (const char *prefix :
               {"OMPI_", "OPAL_", "PMIX_", "PMI_", "HYDRA_"})
            mpi = mpi || var.rfind(prefix, 0) == 0;
          if (!(mpi && options.without_mpi_environment))
            env.push_back(*e);
        }
      env.push_back(nullptr);
      return env;
    }
  } // namespace

  int
  spawn_program(const std::vector<std::string> &argv,
                const SpawnOptions             &options)
  {
    std::vector<char *> args;
    for (const auto &a : argv)
      args.push_back(const_cast<char *>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    if (!options.output_file.empty())
      {
        posix_spawn_file_actions_addopen(&fa,
                                         1,
                                         options.output_file.c_str(),
                                         O_WRONLY | O_CREAT | O_TRUNC,
                                         0644);
        posix_spawn_file_actions_adddup2(&fa, 1, 2);
      }
    else
      {
        posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
        if (options.stderr_fd >= 0)
          posix_spawn_file_actions_adddup2(&fa, options.stderr_fd, 2);
      }
    if (!options.working_directory.empty())
      posix_spawn_file_actions_addchdir_np(&fa,
                                           options.working_directory.c_str());
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    if (options.own_process_group)
      {
        posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
        posix_spawnattr_setpgroup(&attr, 0);
      }
    std::vector<char *> env = child_environment(options);
    pid_t               pid = -1;
    const int           rc =
      posix_spawn(&pid, args[0], &fa, &attr, args.data(), env.data());
    posix_spawnattr_destroy(&attr);
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0)
      throw std::runtime_error("cannot start " + argv.at(0) + ": " +
                               std::strerror(rc));
    return pid;
  }

  namespace
  {
    /// Up to `limit` bytes of the pipe, the rest read and dropped (so
    /// that the child never blocks on a full pipe).
    std::string
    read_head(const int fd, const std::size_t limit)
    {
      std::string text;
      char        buf[4096];
      for (;;)
        {
          const ssize_t n = ::read(fd, buf, sizeof buf);
          if (n < 0 && errno == EINTR)
            continue;
          if (n <= 0)
            break;
          if (text.size() < limit)
            text.append(buf, std::min<std::size_t>(n, limit - text.size()));
        }
      return text;
    }
  } // namespace

  ProgramResult
  run_program(const std::string              &executable,
              const std::vector<std::string> &args,
              const std::string              &working_directory)
  {
    std::vector<std::string> argv{executable};
    argv.insert(argv.end(), args.begin(), args.end());
    ProgramResult r;
    int           fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0)
      return r;
    SpawnOptions options;
    options.working_directory = working_directory;
    options.stderr_fd         = fds[1];
    pid_t pid                 = -1;
    try
      {
        pid = spawn_program(argv, options);
      }
    catch (const std::runtime_error &e)
      {
        ::close(fds[0]);
        ::close(fds[1]);
        r.error_text = e.what();
        return r;
      }
    ::close(fds[1]);
    r.error_text = read_head(fds[0], 2000);
    ::close(fds[0]);
    int raw = 0;
    while (::waitpid(pid, &raw, 0) < 0)
      if (errno != EINTR)
        return r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return r;
  }
} // namespace rockfill::cases
