// Little-endian byte writer and bounds-checked reader for every binary format of the project.
#pragma once

#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

namespace npr {

class ByteWriter {
  public:
    explicit ByteWriter(std::vector<uint8_t>& out) : out_(out) {}
    void u8(uint8_t v) { out_.push_back(v); }
    void u16(uint16_t v) { le(v, 2); }
    void u32(uint32_t v) { le(v, 4); }
    void u64(uint64_t v) { le(v, 8); }
    void f32(float v) {
        uint32_t bits;
        std::memcpy(&bits, &v, 4);
        u32(bits);
    }
    /// LEB128: seven bits a byte, low first.
    void varint(uint64_t v) {
        while (v >= 0x80)
            out_.push_back(uint8_t(v | 0x80)), v >>= 7;
        out_.push_back(uint8_t(v));
    }
    void raw(const void* data, size_t n) {
        auto p = static_cast<const uint8_t*>(data);
        out_.insert(out_.end(), p, p + n);
    }
    size_t size() const { return out_.size(); }

  private:
    void le(uint64_t v, int n) {
        for (int i = 0; i < n; ++i)
            out_.push_back(uint8_t(v >> (8 * i)));
    }
    std::vector<uint8_t>& out_;
};

/// Reads little-endian values; every read checks the remaining length first. A failed read
/// sets the error flag and returns zero, so a decoder checks ok() once per record, not per field.
class ByteReader {
  public:
    explicit ByteReader(std::span<const uint8_t> in) : in_(in) {}
    uint8_t u8() { return uint8_t(le(1)); }
    uint16_t u16() { return uint16_t(le(2)); }
    uint32_t u32() { return uint32_t(le(4)); }
    uint64_t u64() { return le(8); }
    float f32() {
        const uint32_t bits = u32();
        float v;
        std::memcpy(&v, &bits, 4);
        return v;
    }
    /// LEB128 of at most ten bytes; a longer or truncated one fails the reader.
    uint64_t varint() {
        uint64_t v = 0;
        for (int shift = 0; shift < 70; shift += 7) {
            if (!need(1))
                return 0;
            const uint8_t b = in_[pos_++];
            v |= uint64_t(b & 0x7f) << shift;
            if (!(b & 0x80))
                return v;
        }
        ok_ = false;
        return 0;
    }
    bool skip(size_t n) {
        if (!need(n))
            return false;
        pos_ += n;
        return true;
    }
    bool ok() const { return ok_; }
    size_t position() const { return pos_; }
    size_t remaining() const { return in_.size() - pos_; }

  private:
    bool need(size_t n) {
        if (!ok_ || in_.size() - pos_ < n) {
            ok_ = false;
            return false;
        }
        return true;
    }
    uint64_t le(int n) {
        if (!need(size_t(n)))
            return 0;
        uint64_t v = 0;
        for (int i = 0; i < n; ++i)
            v |= uint64_t(in_[pos_ + i]) << (8 * i);
        pos_ += size_t(n);
        return v;
    }
    std::span<const uint8_t> in_;
    size_t pos_ = 0;
    bool ok_ = true;
};

} // namespace npr
