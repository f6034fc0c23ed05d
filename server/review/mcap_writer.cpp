#include "review/mcap_writer.hpp"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <stdexcept>

#include "proto/little_endian.hpp"

namespace server {
namespace {

constexpr std::string_view kMagic{"\x89MCAP0\r\n", 8};

namespace op {
constexpr std::uint8_t header = 0x01, footer = 0x02, schema = 0x03, channel = 0x04, message = 0x05,
                       chunk = 0x06, message_index = 0x07, chunk_index = 0x08, statistics = 0x0b,
                       metadata = 0x0c, metadata_index = 0x0d, summary_offset = 0x0e,
                       data_end = 0x0f;
}  // namespace op

// Little-endian fields, strings and maps as the specification's Serialization section says.
template <class T>
void put(std::string& out, T value) {
    char bytes[sizeof(T)];
    proto::store_le(bytes, value);
    out.append(bytes, sizeof(T));
}

void put_string(std::string& out, std::string_view s) {
    put(out, static_cast<std::uint32_t>(s.size()));
    out.append(s);
}

void put_map(std::string& out, const McapWriter::StringMap& map) {
    std::string entries;
    auto sorted = map;  // keys in order, as a reader's map would give them back
    std::sort(sorted.begin(), sorted.end());
    for (const auto& [key, value] : sorted) {
        put_string(entries, key);
        put_string(entries, value);
    }
    put_string(out, entries);
}

std::string record(std::uint8_t opcode, std::string_view content) {
    std::string out;
    out.reserve(9 + content.size());
    out += static_cast<char>(opcode);
    put(out, static_cast<std::uint64_t>(content.size()));
    out.append(content);
    return out;
}

std::uint32_t crc32_of(std::uint32_t crc, std::string_view bytes) {
    return static_cast<std::uint32_t>(::crc32(crc, reinterpret_cast<const Bytef*>(bytes.data()),
                                              static_cast<uInt>(bytes.size())));
}

}  // namespace

McapWriter::McapWriter(const std::filesystem::path& path, Options options)
    : file_(path), options_(std::move(options)) {
    const std::string magic(kMagic);
    file_.write(magic);
    offset_ = magic.size();
    data_crc_ = crc32_of(0, magic);
    std::string header;
    put_string(header, options_.profile);
    put_string(header, options_.library);
    write_record(op::header, header);
}

void McapWriter::write_record(std::uint8_t opcode, std::string_view content) {
    const std::string bytes = record(opcode, content);
    file_.write(bytes);
    offset_ += bytes.size();
    data_crc_ = crc32_of(data_crc_, bytes);
}

std::uint16_t McapWriter::add_schema(std::string_view name, std::string_view encoding,
                                     std::string_view data) {
    const auto id = ++schema_count_;
    std::string content;
    put(content, id);
    put_string(content, name);
    put_string(content, encoding);
    put_string(content, data);
    write_record(op::schema, content);
    schemas_ += record(op::schema, content);
    return id;
}

std::uint16_t McapWriter::add_channel(std::string_view topic, std::string_view message_encoding,
                                      std::uint16_t schema_id, const StringMap& metadata) {
    const auto id = ++channel_count_;
    std::string content;
    put(content, id);
    put(content, schema_id);
    put_string(content, topic);
    put_string(content, message_encoding);
    put_map(content, metadata);
    write_record(op::channel, content);
    channels_ += record(op::channel, content);
    return id;
}

void McapWriter::write_message(std::uint16_t channel, std::uint64_t log_time_ns,
                               std::string_view data) {
    std::string content;
    content.reserve(22 + data.size());
    put(content, channel);
    put(content, static_cast<std::uint32_t>(channel_messages_[channel]));  // sequence
    put(content, log_time_ns);
    put(content, log_time_ns);  // publish time: the same clock
    content.append(data);
    if (chunk_.empty()) {
        chunk_start_ = log_time_ns;
        chunk_end_ = log_time_ns;
    }
    chunk_index_[channel].emplace_back(log_time_ns, chunk_.size());
    chunk_ += record(op::message, content);
    chunk_start_ = std::min(chunk_start_, log_time_ns);
    chunk_end_ = std::max(chunk_end_, log_time_ns);
    if (message_count_ == 0)
        start_time_ = log_time_ns;
    start_time_ = std::min(start_time_, log_time_ns);
    end_time_ = std::max(end_time_, log_time_ns);
    ++message_count_;
    ++channel_messages_[channel];
    if (chunk_.size() >= options_.chunk_bytes)
        flush_chunk();
}

void McapWriter::write_metadata(std::string_view name, const StringMap& metadata) {
    flush_chunk();  // metadata lives outside chunks
    std::string content;
    put_string(content, name);
    put_map(content, metadata);
    metadata_.emplace_back(std::string(name), offset_);
    metadata_lengths_.push_back(9 + content.size());
    write_record(op::metadata, content);
}

void McapWriter::flush_chunk() {
    if (chunk_.empty())
        return;
    std::string compressed(ZSTD_compressBound(chunk_.size()), '\0');
    const std::size_t size = ZSTD_compress(compressed.data(), compressed.size(), chunk_.data(),
                                           chunk_.size(), options_.zstd_level);
    if (ZSTD_isError(size))
        throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(size));
    compressed.resize(size);

    std::string content;
    put(content, chunk_start_);
    put(content, chunk_end_);
    put(content, static_cast<std::uint64_t>(chunk_.size()));
    put(content, crc32_of(0, chunk_));
    put_string(content, "zstd");
    put(content, static_cast<std::uint64_t>(compressed.size()));
    content += compressed;
    const std::uint64_t chunk_offset = offset_;
    write_record(op::chunk, content);
    const std::uint64_t chunk_length = offset_ - chunk_offset;

    std::string offsets;
    const std::uint64_t indexes_start = offset_;
    for (const auto& [channel, entries] : chunk_index_) {
        put(offsets, channel);
        put(offsets, offset_);
        std::string index;
        put(index, channel);
        put(index, static_cast<std::uint32_t>(entries.size() * 16));
        for (const auto& [time, at] : entries) {
            put(index, time);
            put(index, at);
        }
        write_record(op::message_index, index);
    }

    std::string chunk_index;
    put(chunk_index, chunk_start_);
    put(chunk_index, chunk_end_);
    put(chunk_index, chunk_offset);
    put(chunk_index, chunk_length);
    put_string(chunk_index, offsets);
    put(chunk_index, offset_ - indexes_start);
    put_string(chunk_index, "zstd");
    put(chunk_index, static_cast<std::uint64_t>(compressed.size()));
    put(chunk_index, static_cast<std::uint64_t>(chunk_.size()));
    chunk_indexes_.push_back(record(op::chunk_index, chunk_index));

    chunk_.clear();
    chunk_index_.clear();
}

void McapWriter::close() {
    flush_chunk();
    std::string data_end;
    put(data_end, data_crc_);
    write_record(op::data_end, data_end);

    // The summary, grouped by opcode, and where each group starts.
    const std::uint64_t summary_start = offset_;
    std::string summary;
    std::string summary_offsets;
    auto group = [&](std::uint8_t opcode, const std::string& records) {
        if (records.empty())
            return;
        std::string offset_record;
        offset_record += static_cast<char>(opcode);
        put(offset_record, summary_start + summary.size());
        put(offset_record, static_cast<std::uint64_t>(records.size()));
        summary_offsets += record(op::summary_offset, offset_record);
        summary += records;
    };
    group(op::schema, schemas_);
    group(op::channel, channels_);
    std::string statistics;
    put(statistics, message_count_);
    put(statistics, schema_count_);
    put(statistics, static_cast<std::uint32_t>(channel_count_));
    put(statistics, std::uint32_t{0});  // attachments
    put(statistics, static_cast<std::uint32_t>(metadata_.size()));
    put(statistics, static_cast<std::uint32_t>(chunk_indexes_.size()));
    put(statistics, start_time_);
    put(statistics, end_time_);
    std::string counts;
    for (const auto& [channel, count] : channel_messages_) {
        put(counts, channel);
        put(counts, count);
    }
    put_string(statistics, counts);
    group(op::statistics, record(op::statistics, statistics));
    std::string metadata_indexes;
    for (std::size_t i = 0; i < metadata_.size(); ++i) {
        std::string index;
        put(index, metadata_[i].second);
        put(index, metadata_lengths_[i]);
        put_string(index, metadata_[i].first);
        metadata_indexes += record(op::metadata_index, index);
    }
    group(op::metadata_index, metadata_indexes);
    std::string chunk_indexes;
    for (const auto& index : chunk_indexes_)
        chunk_indexes += index;
    group(op::chunk_index, chunk_indexes);

    const std::uint64_t summary_offset_start = summary_start + summary.size();
    std::string footer_head;
    footer_head += static_cast<char>(op::footer);
    put(footer_head, std::uint64_t{20});
    put(footer_head, summary_start);
    put(footer_head, summary_offset_start);
    const std::uint32_t summary_crc =
        crc32_of(crc32_of(crc32_of(0, summary), summary_offsets), footer_head);
    std::string tail = summary + summary_offsets + footer_head;
    put(tail, summary_crc);
    tail += kMagic;
    file_.write(tail);
    file_.close();
}

}  // namespace server
