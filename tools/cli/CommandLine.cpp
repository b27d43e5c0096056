#include "tools/cli/CommandLine.h"

#include <charconv>
#include <filesystem>
#include <iostream>

#include "framework/base/InputFile.h"
#include "framework/core/PluginLoader.h"
#include "framework/core/Scene.h"

namespace sutura::cli {

SceneArguments parseSceneArguments(const std::vector<std::string>& args, const AllowedOptions& allowed,
                                   const std::string& command) {
  SceneArguments parsed;
  auto valueOf = [&](std::size_t& i, const std::string& option) -> std::string {
    const std::string& a = args[i];
    if (a.size() > option.size() && a.compare(0, option.size() + 1, option + "=") == 0)
      return a.substr(option.size() + 1);
    if (i + 1 >= args.size()) throw UsageError(command + ": " + option + " needs a value");
    return args[++i];
  };
  auto is = [](const std::string& a, const std::string& option) {
    return a == option || a.rfind(option + "=", 0) == 0;
  };
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (allowed.sets && is(a, "--set"))
      parsed.sets.push_back(valueOf(i, "--set"));
    else if (allowed.coarse && is(a, "--coarse")) {
      parsed.coarse.push_back(valueOf(i, "--coarse"));
      if (parsed.coarse.back().empty()) throw UsageError(command + ": --coarse needs PATH.FIELD=VALUE");
    } else if (allowed.out && is(a, "--out")) {
      if (parsed.out) throw UsageError(command + ": --out given twice");
      parsed.out = valueOf(i, "--out");
      if (parsed.out->empty()) throw UsageError(command + ": --out needs a folder");
    } else if (is(a, "--plugin-dir")) {
      const std::string dir = valueOf(i, "--plugin-dir");
      std::error_code ec;
      const std::filesystem::path absolute = std::filesystem::absolute(dir, ec);
      if (dir.empty() || ec || !std::filesystem::is_directory(absolute, ec))
        throw UsageError(command + ": --plugin-dir '" + dir + "' is not a folder");
      parsed.pluginDirs.push_back(absolute.lexically_normal().string());
    } else if (a == "--no-plugins") {
      parsed.noPlugins = true;
    } else if (is(a, "--max-input-mib")) {
      const std::string v = valueOf(i, "--max-input-mib");
      unsigned long long n = 0;
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
      if (ec != std::errc() || end != v.data() + v.size() || n < 1 || n > (1ull << 20))
        throw UsageError(command + ": --max-input-mib takes a number of MiB in [1, 1048576], not '" + v +
                         "'");
      parsed.maxInputMib = n;
    } else if (allowed.plugins && is(a, "--plugin"))
      parsed.plugins.push_back(valueOf(i, "--plugin"));
    else if (a.size() > 1 && a[0] == '-')
      throw UsageError(command + ": unknown option '" + a + "'");
    else if (!allowed.scene)
      throw UsageError(command + ": unexpected argument '" + a + "'");
    else if (!parsed.scene.empty())
      throw UsageError(command + ": one scene at a time (got '" + parsed.scene + "' and '" + a + "')");
    else
      parsed.scene = a;
  }
  if (!parsed.pluginDirs.empty()) setPluginDirs(parsed.pluginDirs);
  if (parsed.noPlugins) setPluginsAllowed(false);
  if (parsed.maxInputMib) setInputFileLimit(*parsed.maxInputMib << 20);
  return parsed;
}

void echoSceneMessages(Scene& scene) {
  for (const Message& m : scene.messages().all())
    (m.severity == Severity::Info ? std::cout : std::cerr) << m.format() << '\n';
  scene.messages().echoTo(&std::cout, &std::cerr);
}

void loadPlugins(const std::vector<std::string>& plugins) {
  for (const auto& p : plugins) loadPlugin(p, {"--plugin " + p, 0});
}

}  // namespace sutura::cli
