// libFuzzer target for the query language's lexer and parser: any text splits into pieces
// and each statement parses to an AST (or a bodyspace::Error at a position); the rewritten
// SQL's map back to the source stays inside the source.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "common/errors.h"
#include "query/lexer.h"
#include "query/parser.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const bodyspace::query::Source src(std::string(reinterpret_cast<const char*>(data), size), "fuzz");
  try {
    for (const auto& piece : bodyspace::query::split_script(src)) {
      if (piece.kind != bodyspace::query::ScriptPiece::statement) continue;
      try {
        const auto st = bodyspace::query::parse_statement(src, piece.begin, piece.end);
        const auto& sql = st.kind == bodyspace::query::ParsedStatement::sql ? st.text : st.create.select;
        for (std::size_t i = 0; i < sql.sql().size(); ++i)
          if (sql.source_offset(i) > src.text().size()) std::abort();
      } catch (const bodyspace::Error&) {
      }
    }
  } catch (const bodyspace::Error&) {
  }
  return 0;
}
