// How a stage body reaches the particle store: an Access says what it reads
// from its own particles, from its halo (the neighbours) and what it writes;
// a FieldView hands out only the columns its Access declares, and touching
// any other throws std::logic_error naming who asked and for what.
//
//   const physics::Access a{{Field::density}, {Field::mass}, {Field::pressure}};
//   physics::FieldView v(&columns, a, "equation of state");
//   const double* rho = v.own(Field::density);   // v.halo(Field::density) would throw
#pragma once

#include "physics/fields.hpp"

#include <array>
#include <atomic>
#include <stdexcept>
#include <string>
#include <utility>

namespace physics {

// What a stage body reads from its own particles, from its halo (the
// neighbours' values) and writes (own particles only: gather form).
struct Access {
    FieldSet own, halo, writes;
    Access& operator|=(const Access& o) {
        own |= o.own;
        halo |= o.halo;
        writes |= o.writes;
        return *this;
    }
    FieldSet reads() const { return own | halo; }
};

// Which columns views handed out, by kind: what a stage body actually
// touches, for the audit that compares it with what it declared
// (engine/audit.hpp). Set from any thread, relaxed: only the union matters.
class AccessLog {
public:
    enum Kind { own_read, halo_read, write, kinds };
    // Loads first: after the first block every call only reads, so the
    // blocks on other threads do not keep taking the cache line from each other.
    void note(Kind k, Field f) {
        auto& flag = seen_[k][static_cast<std::size_t>(f)];
        if (!flag.load(std::memory_order_relaxed)) flag.store(true, std::memory_order_relaxed);
    }
    FieldSet seen(Kind k) const {
        FieldSet s;
        for (std::size_t f = 0; f < seen_[k].size(); ++f)
            if (seen_[k][f].load(std::memory_order_relaxed)) s.set(static_cast<Field>(f));
        return s;
    }

private:
    std::array<std::array<std::atomic<bool>, static_cast<std::size_t>(Field::count)>, kinds>
        seen_{};
};

// Column pointers of the particle store, indexed by field and component
// (nullptr where not allocated).
using FieldColumns = std::array<std::array<double*, 3>, static_cast<std::size_t>(Field::count)>;

class FieldView {
public:
    FieldView() = default;
    // log: where the view notes each column it hands out (none: nullptr).
    FieldView(const FieldColumns* columns, Access access, std::string who, AccessLog* log = nullptr)
        : columns_(columns), access_(std::move(access)), who_(std::move(who)), log_(log) {}

    // A field of the particle being updated (declared own, halo or written).
    const double* own(Field f, int c = 0) const {
        return column(f, c, access_.own | access_.halo | access_.writes, "reads",
                      AccessLog::own_read);
    }
    // A field read at neighbours: must be declared as a halo read.
    const double* halo(Field f, int c = 0) const {
        return column(f, c, access_.halo, "reads halo", AccessLog::halo_read);
    }
    double* write(Field f, int c = 0) const {
        return column(f, c, access_.writes, "writes", AccessLog::write);
    }
    // All three components (nullptr past the allocated ones).
    std::array<const double*, 3> own3(Field f) const { return triple(f, false); }
    std::array<const double*, 3> halo3(Field f) const { return triple(f, true); }
    bool allocated(Field f) const { return (*columns_)[index(f)][0] != nullptr; }
    const Access& access() const { return access_; }
    const std::string& who() const { return who_; }

private:
    static std::size_t index(Field f) { return static_cast<std::size_t>(f); }
    double* column(Field f, int c, const FieldSet& allowed, const char* verb,
                   AccessLog::Kind kind) const {
        if (!allowed.has(f))
            throw std::logic_error(who_ + " " + verb + " '" + std::string(field_name(f)) +
                                   "' without declaring it");
        double* p = (*columns_)[index(f)][static_cast<std::size_t>(c)];
        if (!p)
            throw std::logic_error(who_ + " " + verb + " '" + std::string(field_name(f)) +
                                   "' component " + std::to_string(c) + ", which is not allocated");
        if (log_) log_->note(kind, f);
        return p;
    }
    std::array<const double*, 3> triple(Field f, bool halo) const {
        std::array<const double*, 3> out{};
        for (int c = 0; c < 3; ++c)
            if ((*columns_)[index(f)][static_cast<std::size_t>(c)])
                out[static_cast<std::size_t>(c)] = halo ? this->halo(f, c) : own(f, c);
        return out;
    }

    const FieldColumns* columns_ = nullptr;
    Access access_;
    std::string who_;
    AccessLog* log_ = nullptr;
};

} // namespace physics
