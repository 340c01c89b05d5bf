#include "report/mcap_writer.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

namespace dg::report {

namespace {

// Little-endian fields and the length-prefixed strings and maps of the specification's "Serialization".
struct Bytes {
  std::string s;
  Bytes& u8(std::uint8_t v) { return raw(&v, 1); }
  Bytes& u16(std::uint16_t v) { return le(v, 2); }
  Bytes& u32(std::uint32_t v) { return le(v, 4); }
  Bytes& u64(std::uint64_t v) { return le(v, 8); }
  Bytes& str(const std::string& v) {
    u32(static_cast<std::uint32_t>(v.size()));
    s += v;
    return *this;
  }
  Bytes& raw(const void* p, std::size_t n) {
    s.append(static_cast<const char*>(p), n);
    return *this;
  }
  Bytes& le(std::uint64_t v, int n) {
    for (int i = 0; i < n; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
    return *this;
  }
};

std::string record(McapOp op, const std::string& content) {
  return Bytes().u8(static_cast<std::uint8_t>(op)).u64(content.size()).s + content;
}

const std::array<std::uint32_t, 256>& crc_table() {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  return table;
}

}  // namespace

std::uint32_t crc32(const std::string& data, std::uint32_t crc) {
  const auto& table = crc_table();
  crc = ~crc;
  for (unsigned char b : data) crc = table[(crc ^ b) & 0xff] ^ (crc >> 8);
  return ~crc;
}

McapWriter::McapWriter(std::ostream& out, const std::string& library, std::size_t chunk_bytes)
    : out_(out), chunk_bytes_(chunk_bytes) {
  const std::string magic(kMcapMagic, 8);
  out_ << magic;
  offset_ = magic.size();
  data_crc_ = crc32(magic);
  emit(McapOp::Header, Bytes().str("").str(library).s);
}

void McapWriter::emit(McapOp op, const std::string& content) {
  const std::string r = record(op, content);
  out_ << r;
  offset_ += r.size();
  data_crc_ = crc32(r, data_crc_);
}

void McapWriter::add_to_chunk(McapOp op, const std::string& content) { chunk_ += record(op, content); }

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding, const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_.push_back(Bytes().u16(id).str(name).str(encoding).str(data).s);
  add_to_chunk(McapOp::Schema, schemas_.back());
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding) {
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_.push_back(Bytes().u16(id).u16(schema_id).str(topic).str(message_encoding).u32(0).s);  // no metadata
  add_to_chunk(McapOp::Channel, channels_.back());
  channel_counts_[id] = 0;
  return id;
}

void McapWriter::write(std::uint16_t channel_id, std::uint64_t log_time_ns, const std::string& data) {
  if (channel_id == 0 || channel_id > channels_.size()) throw std::invalid_argument("McapWriter: unknown channel");
  chunk_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  Bytes m;
  m.u16(channel_id).u32(sequence_[channel_id]++).u64(log_time_ns).u64(log_time_ns);
  add_to_chunk(McapOp::Message, m.s + data);
  chunk_start_ = chunk_has_messages_ ? std::min(chunk_start_, log_time_ns) : log_time_ns;
  chunk_end_ = chunk_has_messages_ ? std::max(chunk_end_, log_time_ns) : log_time_ns;
  start_time_ = messages_ ? std::min(start_time_, log_time_ns) : log_time_ns;
  end_time_ = messages_ ? std::max(end_time_, log_time_ns) : log_time_ns;
  chunk_has_messages_ = true;
  ++messages_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= chunk_bytes_) flush_chunk();
}

void McapWriter::flush_chunk() {
  if (chunk_.empty()) return;
  ChunkIndex index{chunk_start_, chunk_end_, offset_, 0, {}, 0, chunk_.size()};
  Bytes c;
  c.u64(chunk_start_).u64(chunk_end_).u64(chunk_.size()).u32(crc32(chunk_)).str("").u64(chunk_.size());
  emit(McapOp::Chunk, c.s + chunk_);
  index.length = offset_ - index.offset;
  const std::uint64_t indexes_start = offset_;
  for (const auto& [channel, entries] : chunk_index_) {
    index.index_offsets[channel] = offset_;
    Bytes m;
    m.u16(channel).u32(static_cast<std::uint32_t>(entries.size() * 16));
    for (const auto& [t, at] : entries) m.u64(t).u64(at);
    emit(McapOp::MessageIndex, m.s);
  }
  index.index_length = offset_ - indexes_start;
  chunks_.push_back(std::move(index));
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
  chunk_start_ = chunk_end_ = 0;
}

void McapWriter::close() {
  if (closed_) return;
  closed_ = true;
  flush_chunk();
  emit(McapOp::DataEnd, Bytes().u32(data_crc_).s);

  // The summary, grouped by opcode, each group found again through a Summary Offset record.
  const std::uint64_t summary_start = offset_;
  std::string summary;
  std::vector<std::string> offsets;
  auto group = [&](McapOp op, const std::vector<std::string>& contents) {
    if (contents.empty()) return;
    const std::uint64_t start = summary_start + summary.size();
    for (const auto& c : contents) summary += record(op, c);
    offsets.push_back(
        record(McapOp::SummaryOffset,
               Bytes().u8(static_cast<std::uint8_t>(op)).u64(start).u64(summary_start + summary.size() - start).s));
  };
  group(McapOp::Schema, schemas_);
  group(McapOp::Channel, channels_);
  Bytes stats;
  stats.u64(messages_)
      .u16(static_cast<std::uint16_t>(schemas_.size()))
      .u32(static_cast<std::uint32_t>(channels_.size()));
  stats.u32(0).u32(0).u32(static_cast<std::uint32_t>(chunks_.size())).u64(start_time_).u64(end_time_);
  stats.u32(static_cast<std::uint32_t>(channel_counts_.size() * 10));
  for (const auto& [channel, n] : channel_counts_) stats.u16(channel).u64(n);
  group(McapOp::Statistics, {stats.s});
  std::vector<std::string> chunk_indexes;
  for (const auto& ci : chunks_) {
    Bytes b;
    b.u64(ci.start_time).u64(ci.end_time).u64(ci.offset).u64(ci.length);
    b.u32(static_cast<std::uint32_t>(ci.index_offsets.size() * 10));
    for (const auto& [channel, at] : ci.index_offsets) b.u16(channel).u64(at);
    b.u64(ci.index_length).str("").u64(ci.records_size).u64(ci.records_size);
    chunk_indexes.push_back(b.s);
  }
  group(McapOp::ChunkIndex, chunk_indexes);

  const std::uint64_t summary_offset_start = summary_start + summary.size();
  for (const auto& o : offsets) summary += o;
  // The footer's CRC covers the summary up to and including its own first two fields.
  const std::string footer_head =
      Bytes().u8(static_cast<std::uint8_t>(McapOp::Footer)).u64(20).u64(summary_start).u64(summary_offset_start).s;
  const std::uint32_t summary_crc = crc32(footer_head, crc32(summary));
  out_ << summary << footer_head << Bytes().u32(summary_crc).s << std::string(kMcapMagic, 8);
  out_.flush();
  if (!out_) throw std::runtime_error("MCAP: write failed");
}

}  // namespace dg::report
