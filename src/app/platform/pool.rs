//! The page's pool: Web Workers, each running the simulation core alone
//! (`worker/`, loaded by `web/worker.js`), that compute a map's cells and
//! advance an ensemble's members off the main thread. Jobs go as text and
//! answers come back as bytes (an ArrayBuffer handed over), with no
//! SharedArrayBuffer, so any static host serves it without COOP/COEP headers.

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use crate::lab::pool::{Answer, Pool, PoolStats};

type Answers = Rc<RefCell<Vec<(u64, Answer)>>>;

pub struct WebPool {
    workers: Vec<web_sys::Worker>,
    answers: Answers,
    /// Workers whose wasm has loaded.
    ready: Rc<RefCell<usize>>,
    /// Each worker's wasm memory, as its last answer said.
    memory: Rc<RefCell<Vec<usize>>>,
    /// The workers' milliseconds inside jobs, as their answers said.
    busy_ms: Rc<RefCell<f64>>,
    _on_message: Vec<Closure<dyn FnMut(web_sys::MessageEvent)>>,
    _on_error: Vec<Closure<dyn FnMut(web_sys::Event)>>,
}

/// The worker's script, beside the page.
const SCRIPT: &str = "worker.js";

impl WebPool {
    /// `n` workers, each loading its wasm as it starts.
    pub fn new(n: usize) -> Result<Self, String> {
        let answers: Answers = Rc::default();
        let ready: Rc<RefCell<usize>> = Rc::default();
        let memory = Rc::new(RefCell::new(vec![0; n]));
        let busy_ms: Rc<RefCell<f64>> = Rc::default();
        let (mut workers, mut on_message, mut on_error) = (Vec::new(), Vec::new(), Vec::new());
        for k in 0..n {
            let w = web_sys::Worker::new(SCRIPT).map_err(|e| format!("{SCRIPT}: {e:?}"))?;
            let (a, up, mem, busy) = (answers.clone(), ready.clone(), memory.clone(), busy_ms.clone());
            let message = Closure::<dyn FnMut(web_sys::MessageEvent)>::new(move |e: web_sys::MessageEvent| {
                let data = e.data();
                let get = |k: &str| js_sys::Reflect::get(&data, &JsValue::from_str(k)).ok();
                if get("ready").is_some_and(|v| v.is_truthy()) {
                    *up.borrow_mut() += 1;
                    return;
                }
                let id = get("id").and_then(|v| v.as_f64()).map_or(u64::MAX, |v| v as u64);
                if let Some(bytes) = get("memory").and_then(|v| v.as_f64()) {
                    mem.borrow_mut()[k] = bytes as usize;
                }
                if let Some(ms) = get("ms").and_then(|v| v.as_f64()) {
                    *busy.borrow_mut() += ms;
                }
                let bytes = get("answer").filter(|v| v.is_instance_of::<js_sys::ArrayBuffer>());
                let answer = match (bytes, get("error").and_then(|v| v.as_string())) {
                    (Some(buf), _) => Ok(js_sys::Uint8Array::new(&buf).to_vec()),
                    (None, Some(why)) => Err(why),
                    _ => Err("a worker's message had no answer".to_string()),
                };
                a.borrow_mut().push((id, answer));
            });
            w.set_onmessage(Some(message.as_ref().unchecked_ref()));
            let a = answers.clone();
            let error = Closure::<dyn FnMut(web_sys::Event)>::new(move |_: web_sys::Event| {
                a.borrow_mut().push((u64::MAX, Err(format!("{SCRIPT} failed to load or crashed"))));
            });
            w.set_onerror(Some(error.as_ref().unchecked_ref()));
            workers.push(w);
            on_message.push(message);
            on_error.push(error);
        }
        Ok(Self { workers, answers, ready, memory, busy_ms, _on_message: on_message, _on_error: on_error })
    }
}

impl Pool for WebPool {
    fn workers(&self) -> usize {
        self.workers.len()
    }

    fn ready(&self) -> usize {
        *self.ready.borrow()
    }

    fn submit_to(&mut self, worker: usize, id: u64, job: String) {
        let Some(w) = self.workers.get(worker % self.workers.len().max(1)) else { return };
        let msg = js_sys::Object::new();
        let _ = js_sys::Reflect::set(&msg, &JsValue::from_str("id"), &JsValue::from_f64(id as f64));
        let _ = js_sys::Reflect::set(&msg, &JsValue::from_str("job"), &JsValue::from_str(&job));
        if let Err(e) = w.post_message(&msg) {
            self.answers.borrow_mut().push((id, Err(format!("posting to a worker: {e:?}"))));
        }
    }

    fn poll(&mut self) -> Vec<(u64, Answer)> {
        std::mem::take(&mut *self.answers.borrow_mut())
    }

    fn stats(&self) -> PoolStats {
        PoolStats { memory: self.memory.borrow().iter().sum(), busy_ms: *self.busy_ms.borrow(), withdrawn: 0 }
    }
}

impl Drop for WebPool {
    fn drop(&mut self) {
        for w in &self.workers {
            w.terminate();
        }
    }
}

/// The page's default: `navigator.hardwareConcurrency - 1` workers, at least 1.
pub fn default_workers() -> usize {
    web_sys::window().map_or(1, |w| w.navigator().hardware_concurrency() as usize).saturating_sub(1).max(1)
}
