// peak_rss COMMAND [ARGS...]: runs COMMAND and prints its peak resident memory and wall time
// on stderr's last line, "peak_rss_kib=N wall_ms=M", then exits with COMMAND's status (128 +
// signal when killed). getrusage's ru_maxrss of the waited child: no tool that setup does not
// install.
#include <chrono>
#include <cstdio>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: peak_rss COMMAND [ARGS...]\n");
        return 2;
    }
    const auto start = std::chrono::steady_clock::now();
    const pid_t child = ::fork();
    if (child < 0) return 2;
    if (child == 0) {
        ::execvp(argv[1], argv + 1);
        std::perror(argv[1]);
        ::_exit(127);
    }
    int status = 0;
    rusage usage{};
    if (::wait4(child, &status, 0, &usage) != child) return 2;
    const auto ms = std::chrono::duration_cast<std::chrono::milliseconds>(
                        std::chrono::steady_clock::now() - start)
                        .count();
    std::fprintf(stderr, "peak_rss_kib=%ld wall_ms=%lld\n", usage.ru_maxrss,
                 static_cast<long long>(ms));
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}
