//! Parameter counts as the paper reports them.

use burn::module::{Module, Param};
use burn::tensor::Tensor;

/// Counts learnable parameters, as torch's `sum(p.numel() for p in m.parameters())`: burn's
/// `num_params` also counts BatchNorm running means and variances (`RunningState` buffers),
/// which this skips by their field names (`running_mean`, `running_var`).
pub fn trainable_params<M: Module>(m: &M) -> usize {
    struct V {
        stack: Vec<String>,
        n: usize,
    }
    impl burn::module::ModuleVisitor for V {
        fn enter_module(&mut self, name: &str, _container_type: &str) {
            self.stack.push(name.to_string());
        }
        fn exit_module(&mut self, _name: &str, _container_type: &str) {
            self.stack.pop();
        }
        fn visit_float<const D: usize>(&mut self, param: &Param<Tensor<D>>) {
            if !self.stack.last().is_some_and(|s| s.starts_with("running_")) {
                self.n += param.lazy_shape().num_elements();
            }
        }
    }
    let mut v = V {
        stack: Vec::new(),
        n: 0,
    };
    m.visit(&mut v);
    v.n
}
