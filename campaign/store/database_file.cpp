#include "store/database_file.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "common/error.hpp"

namespace campaign {

namespace {

using wheelsoil::BadInputError;

constexpr std::string_view kSqliteMagic{"SQLite format 3\0", 16};
constexpr std::size_t kHeaderBytes = 100;

std::uint32_t big_endian(const std::array<unsigned char, kHeaderBytes>& h, std::size_t at) {
  return (std::uint32_t{h[at]} << 24) | (std::uint32_t{h[at + 1]} << 16) | (std::uint32_t{h[at + 2]} << 8) |
         std::uint32_t{h[at + 3]};
}

struct Header {
  std::uintmax_t file_bytes = 0;
  std::uint64_t page_bytes = 0, pages = 0;  // pages: 0 when the header's count is not current
};

// Refuses what is not an SQLite database file; returns its header's figures.
Header read_header(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw BadInputError(fmt::format("{}: is a directory, not a database file (pass --db FILE)", path.string()));
  if (!std::filesystem::is_regular_file(path, ec))
    throw BadInputError(fmt::format("{}: not a regular file", path.string()));
  Header h;
  h.file_bytes = std::filesystem::file_size(path, ec);
  if (h.file_bytes == 0)
    throw BadInputError(fmt::format("{}: an empty file, not a database (truncated? remove it to start a new "
                                    "database)", path.string()));
  std::array<unsigned char, kHeaderBytes> bytes{};
  std::ifstream in(path, std::ios::binary);
  in.read(reinterpret_cast<char*>(bytes.data()), bytes.size());
  const auto got = static_cast<std::size_t>(in.gcount());
  if (!in && got == 0) throw BadInputError(fmt::format("{}: cannot be read", path.string()));
  if (got < kSqliteMagic.size() ||
      std::string_view(reinterpret_cast<const char*>(bytes.data()), kSqliteMagic.size()) != kSqliteMagic)
    throw BadInputError(fmt::format("{}: not an SQLite database (its first bytes are not an SQLite header)",
                                    path.string()));
  if (got < kHeaderBytes)
    throw BadInputError(fmt::format("{}: a truncated SQLite database ({} bytes, shorter than its header)",
                                    path.string(), got));
  const std::uint32_t page = (std::uint32_t{bytes[16]} << 8) | bytes[17];
  h.page_bytes = page == 1 ? 65536 : page;
  // the header's page count is valid when its "version-valid-for" equals the change counter
  if (big_endian(bytes, 92) == big_endian(bytes, 24)) h.pages = big_endian(bytes, 28);
  return h;
}

// "file:<path>?mode=ro[&immutable=1]", the path percent-encoded where a URI needs it
std::string read_only_uri(const std::filesystem::path& path, bool immutable) {
  std::string uri = "file:";
  for (const char c : std::filesystem::absolute(path).string()) {
    if (c == '%' || c == '?' || c == '#') uri += fmt::format("%{:02x}", static_cast<unsigned char>(c));
    else uri += c;
  }
  return uri + (immutable ? "?mode=ro&immutable=1" : "?mode=ro");
}

bool writer_active(const std::filesystem::path& path) {
  std::error_code ec;
  return std::filesystem::exists(path.string() + "-wal", ec);
}

SqliteDb open_read_only(const std::filesystem::path& path) {
  return SqliteDb::open_uri(read_only_uri(path, !writer_active(path)), path.string());
}

}  // namespace

SqliteDb open_database_for_reading(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw BadInputError(fmt::format("no database {} (run a study first, or pass --db)", path.string()));
  read_header(path);
  return open_read_only(path);
}

void check_database_for_writing(const std::filesystem::path& path, int known_schema_version) {
  const std::filesystem::path folder = path.has_parent_path() ? path.parent_path() : ".";
  std::error_code ec;
  if (!std::filesystem::is_directory(folder, ec))
    throw BadInputError(fmt::format("{}: its folder {} does not exist (make it first, or pass another --db)",
                                    path.string(), folder.string()));
  if (!std::filesystem::exists(path, ec)) return;  // a new database
  const Header h = read_header(path);
  // the main file's header is current only while no -wal file holds later commits
  const bool wal = writer_active(path);
  if (!wal && h.pages > 0 && h.file_bytes < h.pages * h.page_bytes)
    throw BadInputError(fmt::format("{}: a truncated database: {} bytes where its header counts {} pages of {} B "
                                    "(restore it from a copy)",
                                    path.string(), h.file_bytes, h.pages, h.page_bytes));
  SqliteDb db = open_read_only(path);
  const int version = schema_version(db);
  if (version > known_schema_version)
    throw BadInputError(fmt::format("{}: database schema version {} is newer than this build knows (up to {}); "
                                    "use a newer build",
                                    path.string(), version, known_schema_version));
  {
    Statement check = db.prepare("PRAGMA quick_check");
    const std::string verdict = check.step() ? check.column_text(0) : "";
    if (verdict != "ok")
      throw BadInputError(fmt::format("{}: a damaged database (SQLite's quick_check: {})", path.string(), verdict));
  }
  std::vector<std::string> tables;
  Statement q = db.prepare("SELECT name FROM sqlite_schema WHERE type = 'table' ORDER BY name");
  for (Statement& row : q.rows()) tables.push_back(row.column_text(0));
  const bool ours = std::find(tables.begin(), tables.end(), "runs") != tables.end() &&
                    std::find(tables.begin(), tables.end(), "studies") != tables.end();
  if ((version == 0 && !tables.empty()) || (version > 0 && !ours))
    throw BadInputError(fmt::format("{}: another program's SQLite database (schema version {}, tables: {}); the "
                                    "campaign schema is not added to it (pass another --db)",
                                    path.string(), version, fmt::join(tables, ", ")));
}

}  // namespace campaign
