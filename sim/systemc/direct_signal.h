// A SystemC signal channel whose writes take effect at once, with no update
// phase and no events. The board binds the Verilated SystemC model's ports to
// these so that it can clock the model inside one b_transport call, a loop of
// plain function calls, instead of two delta cycles of the kernel per clock
// edge (0.8 M clocks/s measured here against over 10 M/s). The model's own
// SC_METHOD runs once, at initialisation, to settle it; the board calls the
// model's evaluation after each edge it drives.
#ifndef VRC_SIM_SYSTEMC_DIRECT_SIGNAL_H_
#define VRC_SIM_SYSTEMC_DIRECT_SIGNAL_H_

#include <systemc>

namespace vrc::sim {

template <class T>
class DirectSignalBase : public sc_core::sc_signal_inout_if<T> {
 public:
  const T& read() const override { return value_; }
  const T& get_data_ref() const override { return value_; }
  void write(const T& v) override { value_ = v; }
  const sc_core::sc_event& value_changed_event() const override {
    return never_;
  }
  const sc_core::sc_event& default_event() const override { return never_; }
  bool event() const override { return false; }
  // For the board's own loop: no virtual call.
  const T& value() const { return value_; }
  void set(const T& v) { value_ = v; }

 protected:
  T value_{};
  sc_core::sc_event never_;
};

template <class T>
class DirectSignal : public DirectSignalBase<T> {};

template <>
class DirectSignal<bool> : public DirectSignalBase<bool> {
 public:
  const sc_core::sc_event& posedge_event() const override { return never_; }
  const sc_core::sc_event& negedge_event() const override { return never_; }
  bool posedge() const override { return false; }
  bool negedge() const override { return false; }
};

}  // namespace vrc::sim

#endif  // VRC_SIM_SYSTEMC_DIRECT_SIGNAL_H_
