#pragma once
// Minimal RFC 4180 CSV: a header row, then rows of the same width; quoted fields may hold commas,
// quotes ("") and newlines. Used by every batch mode of the programs.

#include <istream>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace apps {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  std::vector<std::size_t> row_lines;  ///< 1-based line number where each row starts (for messages)
  /// Column index of `name`, or nullopt.
  std::optional<std::size_t> column(std::string_view name) const;
  /// Column index of `name`; throws dl::InvalidArgument naming the file, the column and the
  /// columns present when it is missing.
  std::size_t require_column(std::string_view name, std::string_view source) const;
};

/// Parses CSV text. Blank lines are skipped; a row with a different number of fields than the header
/// is an error naming the line. Throws dl::InvalidArgument.
CsvTable parse_csv(std::istream& in, std::string_view source);
/// Reads a CSV file; a file that cannot be opened is an InvalidArgument naming it.
CsvTable read_csv_file(const std::string& path);

/// Quotes a field if it holds a comma, quote, CR or LF.
std::string csv_escape(std::string_view field);
/// Writes one row, fields escaped, terminated by '\n'.
void write_csv_row(std::ostream& out, const std::vector<std::string>& fields);

/// Parses a whole string as a finite double; throws InvalidArgument naming `what` otherwise.
double parse_double(std::string_view text, std::string_view what);

}  // namespace apps
