<PHONEME time="0.5" textgrid="reversed-interval.TextGrid"/>
