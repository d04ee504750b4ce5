#include "cli_util.h"

#include <cmath>
#include <sstream>

#include "artisan/common/error.h"

namespace artisan::cli {

std::vector<double> parseNumberList(const std::string& text, std::size_t expected_count,
                                    const std::string& option) {
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(item, &used);
    } catch (const std::exception&) {
      ARTISAN_THROW(option, ": '", item, "' is not a number (in '", text, "')");
    }
    ARTISAN_THROW_UNLESS(
        used == item.size() || item.find_first_not_of(" \t", used) == std::string::npos, option,
        ": '", item, "' is not a number (in '", text, "')");
    ARTISAN_THROW_UNLESS(std::isfinite(value), option, ": '", item, "' is not finite");
    values.push_back(value);
  }
  if (expected_count > 0) {
    ARTISAN_THROW_UNLESS(values.size() == expected_count, option, ": expected ", expected_count,
                         " comma-separated numbers, got ", values.size(), " in '", text, "'");
  }
  return values;
}

void ensureDirectory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  ARTISAN_THROW_UNLESS(!ec && std::filesystem::is_directory(dir), dir.string(),
                       ": cannot create output directory (", ec.message(), ")");
}

}  // namespace artisan::cli
