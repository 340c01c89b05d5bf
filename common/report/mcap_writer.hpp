#pragma once
// A small MCAP writer (mcap.dev specification, major version 0), because Debian ships no MCAP
// library. It writes what indexed readers such as Foxglove need to open a file without scanning it:
// uncompressed chunks each followed by its message indexes, then a summary (schemas, channels,
// statistics, chunk indexes) with summary offsets, and a CRC wherever the format has one.
#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace dg::report {

// CRC-32 (IEEE 802.3, as zlib's crc32) of `data` continued from `crc` (0 to start).
std::uint32_t crc32(const std::string& data, std::uint32_t crc = 0);

enum class McapOp : std::uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Statistics = 0x0B,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

inline constexpr char kMcapMagic[] = "\x89MCAP0\r\n";  // 8 bytes, at both ends of the file

class McapWriter {
 public:
  // Writes the magic and the header (empty profile: messages are plain JSON, no ROS profile).
  McapWriter(std::ostream& out, const std::string& library, std::size_t chunk_bytes = 1 << 20);
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids from 1 on.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic, const std::string& message_encoding);
  // Messages may come in any time order; indexed readers sort by the indexes.
  void write(std::uint16_t channel_id, std::uint64_t log_time_ns, const std::string& data);
  // Ends the data section and writes the summary and footer. Throws std::runtime_error when the
  // stream failed anywhere on the way.
  void close();

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
    std::uint64_t index_length, records_size;
  };

  void emit(McapOp op, const std::string& content);  // to the file, counted in the data section CRC
  void add_to_chunk(McapOp op, const std::string& content);
  void flush_chunk();

  std::ostream& out_;
  std::size_t chunk_bytes_;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<std::string> schemas_, channels_;  // record contents, again in the summary
  std::map<std::uint16_t, std::uint32_t> sequence_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t messages_ = 0, start_time_ = 0, end_time_ = 0;
  // The open chunk: its records, time range and per channel (log_time, offset in the records).
  std::string chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  std::vector<ChunkIndex> chunks_;
  bool closed_ = false;
};

}  // namespace dg::report
