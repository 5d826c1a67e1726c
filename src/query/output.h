// Results as people read them: an aligned table (as the sqlite3 shell's .mode table), CSV
// (RFC 4180) or JSON (an array of objects). CSV and JSON stream row by row; the table holds
// its rows until the end, to align them. A mesh prints as [mesh: N vertices].
#pragma once
#include <memory>
#include <ostream>
#include <string>

#include "query/session.h"

namespace bodyspace::query {

enum class OutputFormat { table, csv, json };

/// "table", "csv", "json". \throw Error(usage) naming the choices otherwise.
OutputFormat parse_output_format(const std::string& name);
std::string to_string(OutputFormat f);

/// A cell as text: integers as they are, reals with up to 15 significant digits (always with
/// a '.' or an exponent), NULL as empty (CSV) or NULL (table), blobs summarised.
std::string cell_text(const Cell& c, bool null_as_word);

std::unique_ptr<ResultSink> make_sink(OutputFormat format, std::ostream& out);

}  // namespace bodyspace::query
