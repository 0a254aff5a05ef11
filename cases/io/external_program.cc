// fork + exec of an external program, its working folder set in the
// child: the folder's name and the arguments never pass through sh.
#include <cases/io/external_program.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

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
    /// The child: only async-signal-safe calls between fork and exec (the
    /// parent may have other threads).
    [[noreturn]] void
    exec_child(const char *exe, char *const argv[], const char *cwd, int err)
    {
      const int null = ::open("/dev/null", O_RDWR);
      if (null < 0 || ::dup2(null, 0) < 0 || ::dup2(null, 1) < 0 ||
          ::dup2(err, 2) < 0 || ::chdir(cwd) != 0)
        ::_exit(127);
      ::execv(exe, argv);
      ::_exit(127);
    }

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
    // everything the child needs is built before fork
    std::vector<std::string> strings{executable};
    strings.insert(strings.end(), args.begin(), args.end());
    std::vector<char *> argv;
    for (auto &s : strings)
      argv.push_back(s.data());
    argv.push_back(nullptr);
    ProgramResult r;
    int           fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0)
      return r;
    const pid_t pid = ::fork();
    if (pid == 0)
      exec_child(executable.c_str(),
                 argv.data(),
                 working_directory.c_str(),
                 fds[1]);
    ::close(fds[1]);
    if (pid < 0)
      {
        ::close(fds[0]);
        return r;
      }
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
