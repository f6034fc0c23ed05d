#pragma once
// An MCAP file writer (format version 0, the MCAP specification's records): messages go into
// zstd-compressed chunks, each followed by its message indexes, and the summary holds the
// schemas, channels, statistics, metadata and chunk indexes with summary offsets, so that a
// reader seeks by time without reading the data. Every CRC is written. One writer, one file.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "review/output_file.hpp"

namespace server {

class McapWriter {
public:
    struct Options {
        std::string library;                // the Header's writer name
        std::string profile;                // "" (no well-known profile)
        std::size_t chunk_bytes = 1 << 20;  // uncompressed records before a chunk is cut
        int zstd_level = 3;                 // 1 (fastest) .. 19
    };
    using StringMap = std::vector<std::pair<std::string, std::string>>;

    // Throws std::runtime_error naming the path when it cannot be created.
    McapWriter(const std::filesystem::path& path, Options options);
    McapWriter(const McapWriter&) = delete;
    McapWriter& operator=(const McapWriter&) = delete;

    // Ids from 1, in the order added. `encoding` "jsonschema", `data` its text.
    std::uint16_t add_schema(std::string_view name, std::string_view encoding,
                             std::string_view data);
    std::uint16_t add_channel(std::string_view topic, std::string_view message_encoding,
                              std::uint16_t schema_id, const StringMap& metadata = {});
    // Times in ns of the file's clock; messages of a channel in non-decreasing log time.
    void write_message(std::uint16_t channel, std::uint64_t log_time_ns, std::string_view data);
    void write_metadata(std::string_view name, const StringMap& metadata);

    // Writes the last chunk, the summary and the footer, and closes; throws when the disk
    // refused any of it.
    void close();

private:
    void write_record(std::uint8_t op, std::string_view content);
    void flush_chunk();

    OutputFile file_;
    Options options_;
    std::uint64_t offset_ = 0;        // bytes written so far
    std::uint32_t data_crc_ = 0;      // of every byte written so far
    std::string schemas_, channels_;  // their records, for the summary
    std::uint16_t schema_count_ = 0, channel_count_ = 0;
    std::vector<std::pair<std::string, std::uint64_t>> metadata_;  // name, offset
    std::vector<std::uint64_t> metadata_lengths_;

    // The open chunk.
    std::string chunk_;
    std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
    std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
    std::vector<std::string> chunk_indexes_;  // ChunkIndex records, written in the summary

    std::uint64_t message_count_ = 0, start_time_ = 0, end_time_ = 0;
    std::map<std::uint16_t, std::uint64_t> channel_messages_;
};

}  // namespace server
