#include "plot/render.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <fstream>
#include <sstream>

namespace campaign::plot {

namespace {

// Runs `program script` in `dir` with stdout and stderr to `log`; returns the exit code
// (127 when the program could not be started).
int run_in(const std::filesystem::path& dir, const std::string& program, const std::string& script,
           const std::filesystem::path& log) {
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
    }
    if (chdir(dir.c_str()) != 0) _exit(126);
    execlp(program.c_str(), program.c_str(), script.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("waitpid failed");
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::string tail(const std::filesystem::path& file, std::size_t max_chars = 600) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  return text.size() > max_chars ? "..." + text.substr(text.size() - max_chars) : text;
}

}  // namespace

void render(const Figure& figure, const PlotContext& ctx, const Drawing& d, const RenderOptions& options) {
  const std::string name(figure.name);
  const std::filesystem::path script = ctx.out_dir / (name + ".gp");
  {
    std::ofstream gp(script);
    if (!gp) throw std::runtime_error("cannot write " + script.string());
    gp << fmt::format(
        "# {}: {}\n# study {} preset {}; made by: {}\n"
        "# Edit and re-run in this folder: gnuplot {}.gp (writes {}.{{{}}} from the .dat files)\n"
        "do for [format in \"{}\"] {{\n"
        "  if (format eq \"png\") {{\n"
        "    set terminal pngcairo size {},{} font \"DejaVu Sans,10\" noenhanced\n"
        "  }} else {{\n"
        "    set terminal svg size {},{} font \"DejaVu Sans,10\" noenhanced background \"white\"\n"
        "  }}\n"
        "  set output \"{}.\".format\n"
        "  reset\n{}\n"
        "  unset multiplot\n"
        "  set output\n"
        "}}\n",
        name, figure.description, ctx.study, ctx.preset, options.made_by, name, name,
        fmt::join(options.formats, ","), fmt::join(options.formats, " "), d.width, d.height, d.width, d.height, name,
        d.body);
  }
  const std::filesystem::path log = ctx.out_dir / (name + ".gnuplot.log");
  const int code = run_in(ctx.out_dir, options.gnuplot, name + ".gp", log);
  if (code == 127)
    throw std::runtime_error(fmt::format(
        "could not run {} for {} (is gnuplot installed? scripts/install-deps.sh installs gnuplot-nox)",
        options.gnuplot, script.string()));
  if (code != 0)
    throw std::runtime_error(
        fmt::format("gnuplot failed (exit {}) on {}:\n{}", code, script.string(), tail(log)));
  if (std::filesystem::file_size(log) == 0) std::filesystem::remove(log);
  for (const std::string& format : options.formats) {
    const std::string ext = "." + format;
    const std::filesystem::path image = ctx.out_dir / (name + ext);
    if (!std::filesystem::exists(image) || std::filesystem::file_size(image) == 0)
      throw std::runtime_error(fmt::format("gnuplot ran {} but left no {} ({}):\n{}", script.string(),
                                           image.string(), ext, tail(log)));
  }
}

FigureOutcome draw_figure(const Figure& figure, PlotContext& ctx, const RenderOptions& options) {
  using Kind = FigureOutcome::Kind;
  if (std::string why = figure.applies(ctx); !why.empty()) return {Kind::kNotApplicable, std::move(why), {}};
  try {
    const Drawing d = figure.draw(ctx);
    render(figure, ctx, d, options);
    return {Kind::kDrawn, "", d.notes};
  } catch (const MissingData& e) {
    return {Kind::kMissingData, e.what(), {}};
  } catch (const std::exception& e) {
    return {Kind::kFailed, e.what(), {}};
  }
}

}  // namespace campaign::plot
