#include "recording/mcap/mcap_reader.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <utility>

#include "recording/recording_error.h"

namespace ehs::recording::mcap {
namespace {

std::string hex32(std::uint32_t v) {
  char b[16];
  std::snprintf(b, sizeof b, "0x%08x", v);
  return b;
}

std::string first_bytes(std::string_view s) {
  std::string out = "[";
  for (std::size_t i = 0; i < s.size() && i < kMagic.size(); ++i) {
    char b[4];
    std::snprintf(b, sizeof b, "%02x", static_cast<unsigned char>(s[i]));
    if (i > 0) out += ' ';
    out += b;
  }
  return out + "]";
}

const char* op_name(std::uint8_t op) {
  switch (static_cast<Op>(op)) {
    case Op::kHeader: return "header";
    case Op::kFooter: return "footer";
    case Op::kSchema: return "schema";
    case Op::kChannel: return "channel";
    case Op::kMessage: return "message";
    case Op::kChunk: return "chunk";
    case Op::kMessageIndex: return "message index";
    case Op::kChunkIndex: return "chunk index";
    case Op::kAttachment: return "attachment";
    case Op::kAttachmentIndex: return "attachment index";
    case Op::kStatistics: return "statistics";
    case Op::kMetadata: return "metadata";
    case Op::kMetadataIndex: return "metadata index";
    case Op::kSummaryOffset: return "summary offset";
    case Op::kDataEnd: return "data end";
  }
  return "unknown";
}

class Parser {
 public:
  Parser(McapFile& f, const ReadLimits& limits) : f_(f), limits_(limits) {}

  void run() {
    const std::string_view all = f_.storage.front();
    if (all.empty()) {
      fail(0, "empty file (0 bytes): not an MCAP recording, or its writer died before "
              "writing the header");
    }
    if (all.size() < kMagic.size() || all.substr(0, kMagic.size()) != kMagic) {
      fail(0, "not an MCAP file: it starts with bytes " + first_bytes(all) +
                  ", expected [89 4d 43 41 50 30 0d 0a] (\\x89MCAP0\\r\\n)");
    }
    // A complete file ends with a footer record and the magic again.
    std::size_t end = all.size();
    const bool closed = ends_with_footer(all);
    if (closed) end = all.size() - kMagic.size() - kFooterRecordBytes;
    std::size_t pos = kMagic.size();
    bool header = false;
    while (pos < end) {
      if (end - pos < kRecordPrefixBytes) {
        cut(pos, end, "an incomplete record prefix");
        return;
      }
      FieldReader prefix(all.substr(pos, kRecordPrefixBytes));
      const std::uint8_t op = prefix.u8();
      const std::uint64_t len = prefix.u64();
      const std::size_t body = pos + kRecordPrefixBytes;
      if (len > end - body) {
        if (closed) {
          fail(pos, std::string("corrupt ") + op_name(op) + " record: its length " +
                        std::to_string(len) + " runs past the end of the file (" +
                        std::to_string(end - body) + " bytes left)");
        }
        cut(pos, end, std::string("a ") + op_name(op) + " record of " + std::to_string(len) +
                          " bytes, of which " + std::to_string(end - body) + " are present");
        return;
      }
      const std::string_view content = all.substr(body, static_cast<std::size_t>(len));
      if (op == static_cast<std::uint8_t>(Op::kFooter) && !closed) {
        cut(body + content.size(), end, "the closing magic after the footer is incomplete");
        return;
      }
      if (!header) {
        if (op != static_cast<std::uint8_t>(Op::kHeader)) {
          fail(pos, std::string("the first record is a ") + op_name(op) + " record, not the header");
        }
        FieldReader r(content);
        f_.profile = std::string(r.str());
        f_.library = std::string(r.str());
        if (!r.ok()) fail(pos, "corrupt header record");
        header = true;
      } else {
        record(pos, op, content, all);
      }
      pos = body + static_cast<std::size_t>(len);
    }
    if (!header) fail(pos, "no header record after the magic");
    if (!closed) {
      cut(pos, end, "");
      return;
    }
    footer(all, end);
  }

 private:
  [[noreturn]] void fail(std::uint64_t offset, const std::string& what) const {
    throw RecordingError(f_.path, offset, what);
  }

  static bool ends_with_footer(std::string_view all) {
    if (all.size() < 2 * kMagic.size() + kFooterRecordBytes) return false;
    if (all.substr(all.size() - kMagic.size()) != kMagic) return false;
    FieldReader r(all.substr(all.size() - kMagic.size() - kFooterRecordBytes, kRecordPrefixBytes));
    return r.u8() == static_cast<std::uint8_t>(Op::kFooter) && r.u64() == kFooterContentBytes;
  }

  // The writer died: keep what was read, say what was lost. `what` empty
  // means the file simply stops after a complete record.
  void cut(std::size_t pos, std::size_t end, const std::string& what) {
    std::string w = f_.path + ": incomplete recording (its writer did not close it: killed or "
                              "crashed?): ";
    if (!what.empty()) {
      w += std::to_string(end - pos) + " bytes from offset " + std::to_string(pos) +
           " discarded (" + what + "); ";
    } else {
      w += "no summary; ";
    }
    w += "the " + std::to_string(f_.messages.size()) + " messages in the " +
         std::to_string(f_.chunks) + " complete chunks before it are intact";
    f_.warning = w;
  }

  void record(std::size_t pos, std::uint8_t op, std::string_view content, std::string_view all) {
    FieldReader r(content);
    switch (static_cast<Op>(op)) {
      case Op::kSchema: schema(pos, r); break;
      case Op::kChannel: channel(pos, r); break;
      case Op::kMessage: message(pos, r); break;
      case Op::kChunk: chunk(pos, r); break;
      case Op::kAttachment: attachment(pos, content); break;
      case Op::kMetadata: {
        if (in_summary_) fail(pos, "metadata record in the summary section");
        Metadata m;
        m.name = std::string(r.str());
        m.entries = r.map();
        if (!r.ok()) fail(pos, "corrupt metadata record");
        f_.metadata.push_back(std::move(m));
        break;
      }
      case Op::kDataEnd: {
        const std::uint32_t stored = r.u32();
        if (!r.ok()) fail(pos, "corrupt data end record");
        if (in_summary_) fail(pos, "a second data end record");
        const std::uint32_t computed = crc32(all.substr(0, pos));
        if (stored != 0 && stored != computed) {
          fail(pos, "data section CRC mismatch (stored " + hex32(stored) + ", computed " +
                        hex32(computed) + "): the file is damaged");
        }
        in_summary_ = true;
        summary_start_ = pos + kRecordPrefixBytes + content.size();
        break;
      }
      case Op::kStatistics: statistics(pos, r); break;
      case Op::kHeader: fail(pos, "a second header record");
      case Op::kFooter: fail(pos, "a footer record before the end of the file");
      default: break;  // indexes are rebuilt from the data; unknown records are skipped (spec)
    }
  }

  void schema(std::size_t pos, FieldReader& r) {
    Schema s;
    s.id = r.u16();
    s.name = std::string(r.str());
    s.encoding = std::string(r.str());
    s.data = std::string(r.str());
    if (!r.ok() || s.id == 0) fail(pos, "corrupt schema record");
    const auto it = f_.schemas.find(s.id);
    if (it != f_.schemas.end()) {
      if (it->second.name != s.name || it->second.data != s.data) {
        fail(pos, "schema " + std::to_string(s.id) + " redefined differently");
      }
      return;
    }
    if (in_summary_) fail(pos, "schema " + std::to_string(s.id) + " only in the summary");
    f_.schemas.emplace(s.id, std::move(s));
  }

  void channel(std::size_t pos, FieldReader& r) {
    Channel c;
    c.id = r.u16();
    c.schema_id = r.u16();
    c.topic = std::string(r.str());
    c.message_encoding = std::string(r.str());
    c.metadata = r.map();
    if (!r.ok()) fail(pos, "corrupt channel record");
    if (c.schema_id != 0 && f_.schemas.count(c.schema_id) == 0) {
      fail(pos, "channel " + std::to_string(c.id) + " (" + c.topic + ") refers to schema " +
                    std::to_string(c.schema_id) + ", which was not defined before it");
    }
    const auto it = f_.channels.find(c.id);
    if (it != f_.channels.end()) {
      if (it->second.topic != c.topic || it->second.schema_id != c.schema_id) {
        fail(pos, "channel " + std::to_string(c.id) + " redefined differently");
      }
      return;
    }
    if (in_summary_) fail(pos, "channel " + std::to_string(c.id) + " only in the summary");
    f_.channels.emplace(c.id, std::move(c));
  }

  void message(std::size_t pos, FieldReader& r) {
    if (in_summary_) fail(pos, "message record in the summary section");
    Message m;
    m.channel_id = r.u16();
    m.sequence = r.u32();
    m.log_time_ns = r.u64();
    m.publish_time_ns = r.u64();
    m.data = r.rest();
    if (!r.ok()) fail(pos, "corrupt message record");
    if (f_.channels.count(m.channel_id) == 0) {
      fail(pos, "message on channel " + std::to_string(m.channel_id) +
                    ", which was not defined before it");
    }
    f_.messages.push_back(m);
  }

  void chunk(std::size_t pos, FieldReader& r) {
    if (in_summary_) fail(pos, "chunk record in the summary section");
    r.u64();  // message start time
    r.u64();  // message end time
    const std::uint64_t size = r.u64();
    const std::uint32_t stored_crc = r.u32();
    const std::string compression(r.str());
    const std::string_view data = r.bytes64();
    if (!r.ok()) fail(pos, "corrupt chunk record: its fields overrun the record");
    if (size > limits_.max_chunk_bytes) {
      fail(pos, "chunk claims " + std::to_string(size) + " uncompressed bytes, more than the " +
                    "limit of " + std::to_string(limits_.max_chunk_bytes));
    }
    std::string raw;
    if (compression == kCompressionNone) {
      if (data.size() != size) {
        fail(pos, "corrupt chunk: " + std::to_string(data.size()) + " bytes stored, " +
                      std::to_string(size) + " claimed");
      }
      raw = std::string(data);
    } else if (compression == kCompressionZstd) {
      raw.resize(static_cast<std::size_t>(size));
      const std::size_t n = ZSTD_decompress(raw.data(), raw.size(), data.data(), data.size());
      if (ZSTD_isError(n)) {
        fail(pos, std::string("corrupt zstd chunk: ") + ZSTD_getErrorName(n));
      }
      if (n != size) {
        fail(pos, "corrupt zstd chunk: " + std::to_string(n) + " bytes decompressed, " +
                      std::to_string(size) + " claimed");
      }
    } else {
      fail(pos, "chunk compression '" + compression + "' is not supported (zstd or none)");
    }
    const std::uint32_t crc = crc32(raw);
    if (stored_crc != 0 && crc != stored_crc) {
      fail(pos, "chunk CRC mismatch (stored " + hex32(stored_crc) + ", computed " + hex32(crc) +
                    "): the chunk is damaged");
    }
    f_.storage.push_back(std::move(raw));
    const std::string_view in = f_.storage.back();
    std::size_t at = 0;
    while (at < in.size()) {
      FieldReader prefix(in.substr(at));
      const std::uint8_t op = prefix.u8();
      const std::uint64_t len = prefix.u64();
      if (!prefix.ok() || len > in.size() - at - kRecordPrefixBytes) {
        fail(pos, "corrupt record at byte " + std::to_string(at) + " inside the chunk");
      }
      FieldReader body(in.substr(at + kRecordPrefixBytes, static_cast<std::size_t>(len)));
      switch (static_cast<Op>(op)) {
        case Op::kSchema: schema(pos, body); break;
        case Op::kChannel: channel(pos, body); break;
        case Op::kMessage: message(pos, body); break;
        default:
          fail(pos, std::string("a ") + op_name(op) + " record inside a chunk");
      }
      at += kRecordPrefixBytes + static_cast<std::size_t>(len);
    }
    ++f_.chunks;
  }

  void attachment(std::size_t pos, std::string_view content) {
    if (in_summary_) fail(pos, "attachment record in the summary section");
    FieldReader r(content);
    Attachment a;
    a.log_time_ns = r.u64();
    a.create_time_ns = r.u64();
    a.name = std::string(r.str());
    a.media_type = std::string(r.str());
    a.data = std::string(r.bytes64());
    const std::size_t covered = content.size() - r.remaining();
    const std::uint32_t stored = r.u32();
    if (!r.ok()) fail(pos, "corrupt attachment record");
    const std::uint32_t crc = crc32(content.substr(0, covered));
    if (stored != 0 && stored != crc) {
      fail(pos, "attachment '" + a.name + "' CRC mismatch (stored " + hex32(stored) +
                    ", computed " + hex32(crc) + ")");
    }
    f_.attachments.push_back(std::move(a));
  }

  void statistics(std::size_t pos, FieldReader& r) {
    Statistics s;
    s.message_count = r.u64();
    s.schema_count = r.u16();
    s.channel_count = r.u32();
    s.attachment_count = r.u32();
    s.metadata_count = r.u32();
    s.chunk_count = r.u32();
    s.message_start_time_ns = r.u64();
    s.message_end_time_ns = r.u64();
    FieldReader counts(r.array());
    while (counts.ok() && counts.remaining() > 0) {
      const std::uint16_t id = counts.u16();
      const std::uint64_t n = counts.u64();
      if (counts.ok()) s.channel_message_counts[id] = n;
    }
    if (!r.ok() || !counts.ok()) fail(pos, "corrupt statistics record");
    f_.summary = std::move(s);
  }

  void footer(std::string_view all, std::size_t footer_pos) {
    if (!in_summary_) {
      fail(footer_pos, "the file has a footer but no data end record before it");
    }
    FieldReader r(all.substr(footer_pos + kRecordPrefixBytes, kFooterContentBytes));
    const std::uint64_t summary_start = r.u64();
    r.u64();  // summary offset start
    const std::uint32_t stored = r.u32();
    if (summary_start != 0 && summary_start != summary_start_) {
      fail(footer_pos, "footer: summary_start " + std::to_string(summary_start) +
                           " is not where the summary starts (" + std::to_string(summary_start_) +
                           ")");
    }
    if (summary_start != 0 && stored != 0) {
      const std::uint32_t crc = crc32(
          all.substr(summary_start_, footer_pos + kRecordPrefixBytes + 16 - summary_start_));
      if (crc != stored) {
        fail(footer_pos, "summary CRC mismatch (stored " + hex32(stored) + ", computed " +
                             hex32(crc) + "): the summary is damaged");
      }
    }
    f_.complete = true;
    if (f_.summary) check_summary(footer_pos);
  }

  // The summary's statistics must describe what was read.
  void check_summary(std::size_t footer_pos) {
    const Statistics& s = *f_.summary;
    std::map<std::uint16_t, std::uint64_t> counts;
    for (const auto& m : f_.messages) ++counts[m.channel_id];
    std::string wrong;
    if (s.message_count != f_.messages.size()) {
      wrong = std::to_string(s.message_count) + " messages in the summary, " +
              std::to_string(f_.messages.size()) + " in the data";
    }
    for (const auto& [id, n] : s.channel_message_counts) {
      const auto it = counts.find(id);
      const std::uint64_t got = it == counts.end() ? 0 : it->second;
      if (got != n && wrong.empty()) {
        wrong = "channel " + std::to_string(id) + ": " + std::to_string(n) +
                " messages in the summary, " + std::to_string(got) + " in the data";
      }
    }
    if (!wrong.empty()) {
      f_.warning = f_.path + ": offset " + std::to_string(footer_pos) +
                   ": the summary disagrees with the data (" + wrong + "); the data is used";
    }
  }

  McapFile& f_;
  const ReadLimits& limits_;
  bool in_summary_ = false;
  std::size_t summary_start_ = 0;
};

}  // namespace

const Channel* McapFile::channel(std::uint16_t id) const {
  const auto it = channels.find(id);
  return it == channels.end() ? nullptr : &it->second;
}

const Channel* McapFile::channel_by_topic(std::string_view topic) const {
  for (const auto& [id, c] : channels) {
    if (c.topic == topic) return &c;
  }
  return nullptr;
}

const Metadata* McapFile::metadata_named(std::string_view name) const {
  for (const auto& m : metadata) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

const Attachment* McapFile::attachment_named(std::string_view name) const {
  for (const auto& a : attachments) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

McapFile parse_mcap(std::string bytes, const std::string& name, const ReadLimits& limits) {
  McapFile f;
  f.path = name;
  f.storage.push_back(std::move(bytes));
  Parser(f, limits).run();
  return f;
}

McapFile read_mcap(const std::string& path, const ReadLimits& limits) {
  // O_NONBLOCK: opening a named pipe must not wait for a writer.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    throw RecordingError(path, 0, std::string("cannot open: ") + std::strerror(errno));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    const bool fifo = S_ISFIFO(st.st_mode);
    const bool dir = S_ISDIR(st.st_mode);
    ::close(fd);
    throw RecordingError(path, 0, std::string("not a regular file (") +
                                      (fifo ? "a named pipe" : dir ? "a directory" : "a device") +
                                      "): a recording is a file");
  }
  std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t done = 0;
  int err = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) err = errno;
    if (n <= 0) break;  // 0: shrank while being read, parse what is there
    done += static_cast<std::size_t>(n);
  }
  ::close(fd);
  if (err != 0) throw RecordingError(path, done, std::string("read failed: ") + std::strerror(err));
  bytes.resize(done);
  return parse_mcap(std::move(bytes), path, limits);
}

}  // namespace ehs::recording::mcap
