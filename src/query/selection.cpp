#include "query/selection.h"

#include "common/errors.h"
#include "query/session.h"

namespace bodyspace::query {
namespace {
class FitIds : public ResultSink {
 public:
  std::vector<std::int64_t> ids;
  void begin(const std::vector<std::string>&) override {}
  void row(const std::vector<Cell>& cells) override {
    if (cells.empty() || cells[0].type != Cell::integer) throw_internal("select_fit_ids: a row without a fit id");
    ids.push_back(cells[0].i);
  }
  void end() override {}
};
}  // namespace

std::vector<std::int64_t> select_fit_ids(const std::filesystem::path& database, const std::string& condition) {
  SessionOptions o;
  o.max_seconds = 0;
  Session session(database, o);
  const std::string text = "SELECT fit_id FROM bodies" +
                           (condition.empty() ? std::string() : " WHERE (" + condition + ")") + " ORDER BY subject_id";
  const Source source(text, "--where");
  FitIds sink;
  session.run(source, 0, text.size(), sink);
  return sink.ids;
}

}  // namespace bodyspace::query
