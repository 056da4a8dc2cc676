#pragma once
/// @file
/// A string of at most N characters stored in place: copying one never allocates, so messages
/// that carry text can cross the loop thread's hand-off buffers.

#include <algorithm>
#include <array>
#include <cstddef>
#include <string_view>

namespace teleop::messages {

template <std::size_t N>
class BoundedString {
 public:
  static constexpr std::size_t kCapacity = N;

  constexpr BoundedString() noexcept = default;
  /// Truncates `text` to N characters.
  constexpr BoundedString(std::string_view text) noexcept { Assign(text); }  // NOLINT

  /// Truncates `text` to N characters. Real-time safe.
  constexpr void Assign(std::string_view text) noexcept {
    size_ = std::min(text.size(), N);
    std::copy_n(text.begin(), size_, chars_.begin());
    std::fill(chars_.begin() + static_cast<std::ptrdiff_t>(size_), chars_.end(), '\0');
  }
  [[nodiscard]] constexpr std::string_view View() const noexcept { return {chars_.data(), size_}; }
  [[nodiscard]] constexpr std::size_t Size() const noexcept { return size_; }

  constexpr bool operator==(const BoundedString&) const noexcept = default;

 private:
  std::array<char, N> chars_{};
  std::size_t size_ = 0;
};

}  // namespace teleop::messages
