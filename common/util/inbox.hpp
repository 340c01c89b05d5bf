#pragma once
// What a service's DDS listener threads hand to its main loop: each received sample becomes one
// call on the loop's state, applied in arrival order by drain(). The listeners only convert and
// queue, so no sample's handling can hold up the others' reception.
#include <functional>
#include <mutex>
#include <vector>

namespace dg::util {

template <class State>
class Inbox {
 public:
  using Input = std::function<void(State&)>;

  void push(Input input) {
    const std::lock_guard<std::mutex> lock(mutex_);
    inputs_.push_back(std::move(input));
  }

  // Applies every queued input to `state`, oldest first. Returns how many.
  std::size_t drain(State& state) {
    std::vector<Input> inputs;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      inputs.swap(inputs_);
    }
    for (auto& input : inputs) input(state);
    return inputs.size();
  }

 private:
  std::mutex mutex_;
  std::vector<Input> inputs_;
};

}  // namespace dg::util
