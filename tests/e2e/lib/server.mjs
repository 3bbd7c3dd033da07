// Starts `volcast serve` on a free port for a test and stops it again.
import { spawn } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
export const repoRoot = path.resolve(here, '../../..');

// VOLCAST_BIN, else the CI build, else the CPU build.
export function volcastBinary(name = 'volcast') {
  if (name === 'volcast' && process.env.VOLCAST_BIN) return process.env.VOLCAST_BIN;
  const dir = process.env.VOLCAST_BIN_DIR;
  const candidates = dir ? [path.join(dir, name)]
    : ['build/ci/bin', 'build/cpu/bin', 'build/release/bin'].map((d) => path.join(repoRoot, d, name));
  const found = candidates.find((p) => existsSync(p));
  if (!found) throw new Error(`no ${name} binary; looked at ${candidates.join(', ')}`);
  return found;
}

export async function startServer(args = [], { timeoutMs = 20000, backend = 'cpu' } = {}) {
  const bin = volcastBinary();
  const child = spawn(bin, ['serve', '--port', '0', '--backend', backend, ...args],
                      { stdio: ['ignore', 'pipe', 'pipe'] });
  let stdout = '', stderr = '';
  child.stdout.on('data', (d) => { stdout += d; });
  child.stderr.on('data', (d) => { stderr += d; });
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`volcast serve did not start:\n${stdout}${stderr}`)), timeoutMs);
    const check = () => {
      const m = /volcast serve: (http:\/\/[^\s]+)/.exec(stdout);
      if (m) { clearTimeout(timer); resolve(m[1]); }
    };
    child.stdout.on('data', check);
    child.on('exit', (code) => {
      clearTimeout(timer);
      reject(new Error(`volcast serve exited with ${code}:\n${stdout}${stderr}`));
    });
  });
  const u = new URL(url);
  return {
    child, url, host: u.hostname, port: Number(u.port),
    output: () => stdout + stderr,
    rssKiB: () => rssKiB(child.pid),
    async stop() {
      if (child.exitCode !== null) return child.exitCode;
      const exited = new Promise((resolve) => child.once('exit', (code, signal) => resolve(code ?? signal)));
      child.kill('SIGTERM');
      const t = setTimeout(() => child.kill('SIGKILL'), 5000);
      const code = await exited;
      clearTimeout(t);
      return code;
    },
  };
}

// Resident set size of a process, from /proc.
export function rssKiB(pid) {
  const m = /VmRSS:\s+(\d+) kB/.exec(readFileSync(`/proc/${pid}/status`, 'utf8'));
  return m ? Number(m[1]) : NaN;
}
